// Batched simulation: many cases stepped together, four to a SIMD pack, each lane the step() of its own model
// (its fast path, or its sampled loop with actuator limits; docs/performance.md, "Batched simulation").
#pragma once
#include <cstddef>
#include <span>

#include "ftcsim/core/simulate.hpp"

namespace ftcsim {

// The instruction set of the batch kernel: chosen from the CPU (AVX2 and FMA where present), or forced.
enum class BatchIsa { automatic, avx2, portable };
inline constexpr EnumName<BatchIsa> kBatchIsaNames[] = {{"auto", BatchIsa::automatic}, {"avx2", BatchIsa::avx2}, {"portable", BatchIsa::portable}};
inline constexpr const char* to_string(BatchIsa v) { return name_of(kBatchIsaNames, v); }

// The heading's sin and cos in the batch: the kernel's polynomial (within kBatchSinCosMaxUlp of libm), or libm's
// own, which makes every lane equal simulate() bit for bit at about the scalar loop's speed.
enum class BatchSinCos { polynomial, libm };
inline constexpr EnumName<BatchSinCos> kBatchSinCosNames[] = {{"polynomial", BatchSinCos::polynomial}, {"libm", BatchSinCos::libm}};
inline constexpr const char* to_string(BatchSinCos v) { return name_of(kBatchSinCosNames, v); }

struct BatchOptions {
  BatchIsa isa{BatchIsa::automatic};
  BatchSinCos sincos{BatchSinCos::polynomial};
};

// The instruction set `isa` resolves to on this CPU; throws std::invalid_argument for avx2 where the CPU (or
// this build) has none.
BatchIsa resolve_batch_isa(BatchIsa isa);

// Whether a model runs in a batch: the linear-map fast path, or the sampled loop with actuator limits or lag under
// pinv, weighted_pinv or column_removal (desaturation none or scale), or that loop with the health stage per
// sample (the noisy path: encoders, the pose sensor, the detector); Euler (a continuous hold is the same under
// Euler), the kinematic plant, no LOS or unicycle phase, no plug-in.
bool batchable(const Model& model);
// Whether two batchable models can share one pack: the same variant, trajectory and step (one reference serves
// both).
bool same_batch(const Model& a, const Model& b);

// Runs the models and writes their results, out[i] for models[i]. Batchable models that can share are stepped
// together; the rest run simulate(). Each result is independent of the others in the call: a case gives the same
// result alone, in any batch and in any shard. With BatchSinCos::libm it equals simulate(*models[i]) bit for bit.
void simulate_batch(std::span<const Model* const> models, std::span<RunResult> out, const BatchOptions& opt = {});

// The kernel's sin and cos of x (for its tests).
void batch_sincos(BatchIsa isa, std::span<const double> x, std::span<double> s, std::span<double> c);

}  // namespace ftcsim
