#include <catch2/catch.hpp>

#include "ftcsim/io/output/outputs.hpp"
#include "ftcsim/io/output/json_text.hpp"
#include "ftcsim/io/format/csv.hpp"
#include "ftcsim/io/format/sha256.hpp"

#include <limits>
#include <sstream>

using ftcsim::io::csv_field;
using ftcsim::io::sha256_hex;

TEST_CASE("SHA-256 matches the FIPS 180-4 test vectors") {
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(sha256_hex(std::string(1000000, 'a')) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // sha256sum of bytes 0x00..0xff (printf "$(printf '\\x%02x' $(seq 0 255))" | sha256sum).
  std::string all;
  for (int b = 0; b < 256; ++b) all += static_cast<char>(b);
  CHECK(sha256_hex(all) == "40aff2e9d2d8922e47afd4648e6967497158785fbd1da870e7110266bf944880");
}

TEST_CASE("CSV fields are quoted only when needed") {
  CHECK(csv_field("plain") == "plain");
  CHECK(csv_field("a,b") == "\"a,b\"");
  CHECK(csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
}

TEST_CASE("CsvReader: quotes, escaped quotes, newlines in quotes, comments, records across its buffer") {
  using ftcsim::io::CsvReader;
  using ftcsim::io::CsvRecord;
  const std::string big(200000, 'x');  // longer than the reader's 64 KiB buffer
  std::istringstream in("a,\"b,c\",\"say \"\"hi\"\"\"\n"
                        "  # a comment, with \"quotes\n"
                        "x#y,\"two\nlines\",\n" +
                        big + "," + big + "\n"
                        "last,line");
  CsvReader rd(in, true);
  CsvRecord r;
  REQUIRE(rd.next(r));
  CHECK(r.value == std::vector<std::string>{"a", "b,c", "say \"hi\""});
  CHECK(r.raw(1) == "\"b,c\"");
  CHECK(r.line == 1);
  CHECK(r.offset == 0);
  REQUIRE(rd.next(r));  // the comment line is skipped; '#' inside a field is data
  CHECK(r.value == std::vector<std::string>{"x#y", "two\nlines", ""});
  CHECK(r.line == 3);
  const std::uint64_t third = r.offset;
  CHECK(third == std::string("a,\"b,c\",\"say \"\"hi\"\"\"\n  # a comment, with \"quotes\n").size());
  REQUIRE(rd.next(r));
  CHECK(r.line == 5);
  REQUIRE(r.value.size() == 2);
  CHECK(r.value[0] == big);
  CHECK(r.value[1] == big);
  CHECK(r.text == big + "," + big);
  REQUIRE(rd.next(r));
  CHECK(r.value == std::vector<std::string>{"last", "line"});
  CHECK_FALSE(r.terminated);
  CHECK(r.line == 6);
  CHECK_FALSE(rd.next(r));
  rd.seek(third, 3);  // back to the third record
  REQUIRE(rd.next(r));
  CHECK(r.value == std::vector<std::string>{"x#y", "two\nlines", ""});
  CHECK(r.line == 3);
  // Without comment skipping a '#' line is a record; a record past the limit is an error naming its line.
  std::istringstream in2("# not a comment\n" + big + "\n");
  CsvReader rd2(in2, false, 1000);
  REQUIRE(rd2.next(r));
  CHECK(r.value == std::vector<std::string>{"# not a comment"});
  CHECK_THROWS_WITH(rd2.next(r), Catch::Contains("line 2: a record longer than 1000 bytes"));
}

TEST_CASE("JsonText writes a string as ordered_json::dump does, whichever byte stands wherever") {
  // The writer passes a string through unescaped when it holds only printable ASCII without quote and
  // backslash: every byte value at every position of strings of 1 to 17 bytes, as a key and as a value.
  std::size_t checked = 0;
  for (std::size_t len = 1; len <= 17; ++len)
    for (std::size_t pos = 0; pos < len; ++pos)
      for (int b = 0; b < 256; ++b) {
        std::string s(len, 'a');
        s[pos] = static_cast<char>(b);
        const std::string want = nlohmann::ordered_json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
        ftcsim::io::JsonText v;
        v.value(s);
        ftcsim::io::JsonText k;
        k.begin_object().key(s).value(1).end_object();
        if (v.str() != want || k.str() != "{" + want + ":1}") {
          INFO("length " << len << ", byte " << b << " at " << pos);
          CHECK(v.str() == want);
          CHECK(k.str() == "{" + want + ":1}");
        }
        ++checked;
      }
  CHECK(checked == 17 * 18 / 2 * 256);
}

TEST_CASE("JsonText writes the bytes of ordered_json::dump, JsonBuilder builds the same document") {
  using nlohmann::ordered_json;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  // The reference: nlohmann's own tree and dump (non-finite numbers are written as null).
  ordered_json ref = ordered_json::object();
  ref["numbers"] = {0.0, -0.0, 0.1, 1e-5, 1e21, 100.0, -2.5e-300, 123456789.125, 5e-324};
  ref["non_finite"] = {nan, -inf};
  ref["ints"] = {0, -7, std::numeric_limits<std::int64_t>::min()};
  ref["big"] = std::numeric_limits<std::uint64_t>::max();
  ref["strings"] = {"plain", "say \"hi\"", "back\\slash", "line\nbreak", std::string("ctl\x01"), "tab\t", "caf\xc3\xa9",
                    std::string("bad \xff byte"), ""};
  ref["flags"] = {true, false, nullptr};
  ref["nested"] = {{"empty_object", ordered_json::object()}, {"empty_array", ordered_json::array()},
                   {"deep", {{"a", {1, {2, 3}}}}}};
  const std::string expected = ref.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);

  auto write = [&](auto& w) {
    w.begin_object();
    w.key("numbers").begin_array();
    for (double v : {0.0, -0.0, 0.1, 1e-5, 1e21, 100.0, -2.5e-300, 123456789.125, 5e-324}) w.value(v);
    w.end_array();
    w.key("non_finite").begin_array().value(nan).value(-inf).end_array();
    w.key("ints").begin_array().value(0).value(-7).value(std::numeric_limits<std::int64_t>::min()).end_array();
    w.key("big").value(std::numeric_limits<std::uint64_t>::max());
    w.key("strings").begin_array();
    for (const std::string s : {"plain", "say \"hi\"", "back\\slash", "line\nbreak", "ctl\x01", "tab\t", "caf\xc3\xa9",
                                "bad \xff byte", ""})
      w.value(s);
    w.end_array();
    w.key("flags").begin_array().value(true).value(false).value(nullptr).end_array();
    w.key("nested").value(ref["nested"]);  // a whole tree handed over
    w.end_object();
  };
  ftcsim::io::JsonText text;
  write(text);
  CHECK(text.str() == expected);
  ftcsim::io::JsonBuilder built;
  write(built);
  CHECK(built.take().dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) == expected);
}
