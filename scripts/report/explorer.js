// The heat-map explorer of a sweep report (docs/report.md, "The page"): the median of the chosen metric over the
// ok cases of each cell, by the chosen rows, columns and facets, computed here from the cases report.py embeds.
// With #selftest in the address it checks itself: its cells of the default layout against report.py's medians,
// then that each control changes what is drawn; the verdict goes to <body data-selftest>.
(function () {
  'use strict';
  var E = window.EXPLORER;
  if (!E) return;
  var byName = {};
  E.columns.forEach(function (c) { byName[c.name] = c; });
  var metricOf = {};
  E.metrics.forEach(function (m) { metricOf[m.name] = m; });
  var n = E.ok.length;
  var $ = function (id) { return document.getElementById(id); };
  var SEP = '\u0001', KEY = '\u0002';

  function median(a) {
    a = a.slice().sort(function (x, y) { return x - y; });
    var k = a.length >> 1;
    return a.length % 2 ? a[k] : (a[k - 1] + a[k]) / 2;
  }
  function fmt(v, digits) {
    if (v === null || !isFinite(v)) return '–';
    return String(Number(Number(v).toPrecision(digits)));
  }
  function esc(s) {
    return String(s).replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
  }
  function facetCount(cols) {
    var seen = {};
    for (var i = 0; i < n; i++) seen[cols.map(function (c) { return c.index[i]; }).join(SEP)] = 1;
    return Object.keys(seen).length;
  }

  // The layout the controls say; beyond E.max_maps maps the last facet columns are pooled, as report.py does.
  function current() {
    var f = $('ex-facet').value;
    return { metric: $('ex-metric').value, rows: $('ex-rows').value, cols: $('ex-cols').value,
             facets: f === '' ? [] : f.split(',') };
  }
  function compute(L) {
    var m = metricOf[L.metric], R = byName[L.rows], C = L.cols ? byName[L.cols] : null;
    var F = L.facets.filter(function (f) { return f !== L.rows && f !== L.cols; }).map(function (f) { return byName[f]; });
    var pooled = [];
    while (F.length && facetCount(F) > E.max_maps) pooled.unshift(F.pop().name);
    var cells = {}, facets = {};
    for (var i = 0; i < n; i++) {
      var fidx = F.map(function (c) { return c.index[i]; });
      var fkey = fidx.join(SEP);
      facets[fkey] = fidx;
      var key = fkey + KEY + R.index[i] + KEY + (C ? C.index[i] : 0);
      var cell = cells[key] || (cells[key] = { good: [], bad: 0 });
      var v = m.values[i];
      if (E.ok[i] && v !== null) cell.good.push(v); else cell.bad++;
    }
    var order = Object.keys(facets).sort(function (a, b) {
      var x = facets[a], y = facets[b];
      for (var k = 0; k < x.length; k++) if (x[k] !== y[k]) return x[k] - y[k];
      return 0;
    });
    var pos = m.values.filter(function (v, i) { return E.ok[i] && v !== null && v > 0; });
    var lo = pos.length ? Math.min.apply(null, pos) : 1e-6, hi = pos.length ? Math.max.apply(null, pos) : 1;
    if (!(hi > lo)) hi = lo * 10;
    return { m: m, R: R, C: C, F: F, pooled: pooled, cells: cells, facets: facets, order: order, lo: lo, hi: hi };
  }
  function facetTitle(S, fkey) {
    if (!S.F.length) return 'all cases';
    return S.F.map(function (c, k) { return c.title + ' ' + (c.values[S.facets[fkey][k]] || '(blank)'); }).join(', ');
  }
  // The medians by value, keyed as report.py keys its own: facet values, row value, column value.
  function medians(S) {
    var out = {};
    Object.keys(S.cells).forEach(function (key) {
      var c = S.cells[key];
      if (!c.good.length) return;
      var p = key.split(KEY), fidx = p[0] === '' ? [] : p[0].split(SEP).map(Number);
      var fv = S.F.map(function (col, k) { return col.values[fidx[k]]; }).join(SEP);
      out[fv + KEY + S.R.values[+p[1]] + KEY + (S.C ? S.C.values[+p[2]] : '')] = median(c.good);
    });
    return out;
  }

  var pending = [];
  function draw() {
    var S = compute(current());
    var box = $('ex-maps');
    while (box.firstChild) box.removeChild(box.firstChild);
    var llo = Math.log10(S.lo), lhi = Math.log10(S.hi);
    var ticks = [], text = [];
    for (var e = Math.floor(llo); e <= Math.ceil(lhi); e++) {
      [1, 2, 5].forEach(function (k) {
        var t = Math.log10(k) + e;
        if (t >= llo - 1e-9 && t <= lhi + 1e-9) { ticks.push(t); text.push(fmt(k * Math.pow(10, e), 3)); }
      });
    }
    var unit = S.m.unit;
    $('ex-note').textContent = 'Each cell: the median of ' + S.m.name + ' [' + unit + '] over its ok cases; ✗n: n cases not ok; ' +
      'grey: no ok case. One logarithmic colour scale for all maps.' +
      (S.pooled.length ? ' More than ' + E.max_maps + ' maps: pooled over ' + S.pooled.join(', ') + '.' : '');
    var rowsV = S.R.values, colsV = S.C ? S.C.values : [''];
    S.order.forEach(function (fkey, i) {
      var z = [], hover = [], notes = [];
      rowsV.forEach(function (rv, r) {
        var zr = [], hr = [];
        colsV.forEach(function (cv, c) {
          var cell = S.cells[fkey + KEY + r + KEY + c] || { good: [], bad: 0 };
          var where = (S.R.title + ' ' + rv) + (S.C ? ', ' + S.C.title + ' ' + cv : '');
          if (!cell.good.length) {
            zr.push(null);
            hr.push(esc(where) + ': no ok case of ' + cell.bad);
            return;
          }
          var med = median(cell.good);
          zr.push(Math.log10(Math.min(Math.max(med, S.lo), S.hi)));
          hr.push(esc(where) + '<br>median ' + fmt(med, 4) + ' ' + unit + ' over ' + cell.good.length + ' ok case(s)' +
                  (cell.bad ? ', ' + cell.bad + ' not ok' : '') + '<br>range ' + fmt(Math.min.apply(null, cell.good), 3) +
                  ' .. ' + fmt(Math.max.apply(null, cell.good), 3) + ' ' + unit);
          notes.push({ x: c, y: r, text: fmt(med, 2) + (cell.bad ? ' ✗' + cell.bad : ''), showarrow: false,
                       font: { size: 10, color: (zr[c] - llo) / (lhi - llo || 1) > 0.6 ? 'black' : 'white' } });
        });
        z.push(zr);
        hover.push(hr);
      });
      var div = document.createElement('div');
      div.className = 'explorer-map';
      div.id = 'ex-map-' + (i + 1);
      box.appendChild(div);
      var title = esc(S.m.name + ' [' + unit + '], ' + facetTitle(S, fkey));
      var trace = { type: 'heatmap', z: z, x: colsV.map(function (v, c) { return c; }), y: rowsV.map(function (v, r) { return r; }),
                    hovertext: hover, hoverinfo: 'text', colorscale: 'Viridis', zmin: llo, zmax: lhi, xgap: 1, ygap: 1,
                    colorbar: { tickvals: ticks, ticktext: text, title: { text: esc(unit) + ' (log)' } } };
      var layout = { title: { text: title, font: { size: 14 }, x: 0.01, xanchor: 'left' }, height: 110 + 26 * rowsV.length,
                     width: Math.max(520, 260 + 80 * colsV.length), margin: { l: 10, r: 10, t: 50, b: 60 },
                     xaxis: { tickvals: colsV.map(function (v, c) { return c; }), ticktext: colsV.map(esc), automargin: true,
                              title: { text: S.C ? esc(S.C.title) : '' }, side: 'bottom' },
                     yaxis: { tickvals: rowsV.map(function (v, r) { return r; }), ticktext: rowsV.map(esc), automargin: true,
                              autorange: 'reversed' },
                     annotations: notes, plot_bgcolor: '#eee', font: { family: 'DejaVu Sans, Arial, sans-serif', size: 11 } };
      pending.push(Plotly.newPlot(div, [trace], layout, { displaylogo: false }));
    });
    return S;
  }

  ['ex-metric', 'ex-rows', 'ex-cols', 'ex-facet'].forEach(function (id) { $(id).addEventListener('change', draw); });
  draw();
  window.explorerReady = function () { return Promise.all(pending); };

  if (location.hash !== '#selftest') return;
  var fails = [], checks = 0;
  function check(ok, what) { checks++; if (!ok) fails.push(what); }
  function set(id, v) { $(id).value = v; $(id).dispatchEvent(new Event('change')); }
  function first() { var d = $('ex-map-1'); return d && d.data ? d.data[0] : null; }
  try {
    var want = E.expected, got = medians(compute(current()));
    var wk = Object.keys(want).sort(), gk = Object.keys(got).sort();
    check(wk.length > 0 && wk.join(KEY) === gk.join(KEY), 'the default maps have report.py\'s cells (' + gk.length + ' of ' + wk.length + ')');
    wk.forEach(function (k) { check(got[k] === want[k], 'cell ' + k.replace(/[\u0001\u0002]/g, ' | ') + ': ' + got[k] + ' != ' + want[k]); });
    var z0 = JSON.stringify(first().z), maps0 = $('ex-maps').children.length;
    var other = E.metrics.filter(function (m) { return m.name !== E.defaults.metric; })[0];
    if (other) {
      set('ex-metric', other.name);
      check(JSON.stringify(first().z) !== z0, 'choosing ' + other.name + ' changes the drawn values');
      check($('ex-map-1').layout.title.text.indexOf(other.name) === 0, 'and the title names it');
      set('ex-metric', E.defaults.metric);
    }
    var y0 = JSON.stringify($('ex-map-1').layout.yaxis.ticktext);
    var alt = E.columns.filter(function (c) { return c.name !== E.defaults.rows && c.values.length > 1; })[0];
    if (alt) {
      set('ex-rows', alt.name);
      check(JSON.stringify($('ex-map-1').layout.yaxis.ticktext) !== y0, 'choosing rows ' + alt.name + ' changes the rows drawn');
      set('ex-rows', E.defaults.rows);
    }
    set('ex-facet', '');
    check($('ex-maps').children.length === 1, 'facet none draws one map (' + $('ex-maps').children.length + ')');
    set('ex-facet', E.defaults.facets.join(','));
    check($('ex-maps').children.length === maps0, 'the default facets draw ' + maps0 + ' maps again');
    check(JSON.stringify(first().z) === z0, 'and the same values');
  } catch (err) {
    fails.push('exception: ' + err);
  }
  document.body.setAttribute('data-selftest', fails.length ? 'fail: ' + fails.slice(0, 5).join('; ') : 'pass: ' + checks + ' checks');
})();
