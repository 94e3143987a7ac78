// The ensemble engine (engine.h) on SIMD lanes of double: Highway's vectors wrapped in a lane type
// with the arithmetic the templated flow and Odeint's tableau are written in, and Highway's vector
// sin, cos, exp and log (hwy/contrib/math, accurate to a few ulp, no fast-math). This file is
// compiled once per instruction set (foreach_target.h) and the best one the machine has is chosen
// at run time (HWY_DYNAMIC_DISPATCH), so the default build reaches AVX2 and AVX-512.
//
// Every function here that runs the engine is `flatten`: the flow, Odeint's stepper and the step
// rule are generic templates, which GCC inlines into the per-instruction-set caller (a generic
// function may not inline a target-specific one, the reverse is allowed); without it each lane
// operation would be a call.
#include "wip/ensemble.h"

#include <algorithm>
#include <cstdint>

#include "wip/error.h"
#include "wip/field_mention.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "ensemble/simd.cc"  // relative to lib/src, a private include directory
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>

#include "engine.h"
#include "ensemble_testing.h"
#include "sampled.h"

#if defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define WIP_ENSEMBLE_FLATTEN __attribute__((flatten))
#else
#define WIP_ENSEMBLE_FLATTEN
#endif

HWY_BEFORE_NAMESPACE();
namespace wip::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// K vectors of doubles as one lane type of K x Lanes(D) lanes, each operation applied to every
// vector: K independent dependency chains, which the out-of-order core overlaps (the right-hand
// side is a chain of ~80 dependent flops, the vector sin and cos two polynomials).
template <class D, int K>
struct Pack {
  static constexpr int kLanes = static_cast<int>(hn::MaxLanes(D()));
  static constexpr int kWidth = K * kLanes;
  hn::Vec<D> v[K];
  Pack() = default;
  Pack(double x) {  // NOLINT: a double broadcasts, as in the flow's algebra
    for (int j = 0; j < K; ++j) v[j] = hn::Set(D(), x);
  }
  static Pack Load(const double* p) {
    Pack r;
    for (int j = 0; j < K; ++j) r.v[j] = hn::Load(D(), p + j * kLanes);
    return r;
  }
  void Store(double* p) const {
    for (int j = 0; j < K; ++j) hn::Store(v[j], D(), p + j * kLanes);
  }
  // Each vector through f: the pack's result.
  template <typename F>
  static Pack Map(F&& f) {
    Pack r;
    for (int j = 0; j < K; ++j) r.v[j] = f(j);
    return r;
  }
};

// A mask of a pack's lanes (the result of a comparison).
template <class D, int K>
struct PackMask {
  hn::Mask<D> m[K];
  template <typename F>
  static PackMask Map(F&& f) {
    PackMask r;
    for (int j = 0; j < K; ++j) r.m[j] = f(j);
    return r;
  }
};

#define WIP_PACK_OPERATOR(op, Fn)                                                            \
  template <class D, int K>                                                                  \
  inline Pack<D, K> operator op(const Pack<D, K>& a, const Pack<D, K>& b) {                  \
    return Pack<D, K>::Map([&](int j) { return hn::Fn(a.v[j], b.v[j]); });                   \
  }                                                                                          \
  template <class D, int K>                                                                  \
  inline Pack<D, K> operator op(double a, const Pack<D, K>& b) { return Pack<D, K>(a) op b; } \
  template <class D, int K>                                                                  \
  inline Pack<D, K> operator op(const Pack<D, K>& a, double b) { return a op Pack<D, K>(b); } \
  template <class D, int K>                                                                  \
  inline Pack<D, K>& operator op##=(Pack<D, K>& a, const Pack<D, K>& b) { return a = a op b; }
WIP_PACK_OPERATOR(+, Add)
WIP_PACK_OPERATOR(-, Sub)
WIP_PACK_OPERATOR(*, Mul)
WIP_PACK_OPERATOR(/, Div)
#undef WIP_PACK_OPERATOR

template <class D, int K>
inline Pack<D, K> operator-(const Pack<D, K>& a) {
  return Pack<D, K>::Map([&](int j) { return hn::Neg(a.v[j]); });
}

#define WIP_PACK_COMPARISON(op)                                                              \
  template <class D, int K>                                                                  \
  inline PackMask<D, K> operator op(const Pack<D, K>& a, const Pack<D, K>& b) {              \
    return PackMask<D, K>::Map([&](int j) { return a.v[j] op b.v[j]; });                     \
  }                                                                                          \
  template <class D, int K>                                                                  \
  inline PackMask<D, K> operator op(const Pack<D, K>& a, double b) { return a op Pack<D, K>(b); } \
  template <class D, int K>                                                                  \
  inline PackMask<D, K> operator op(double a, const Pack<D, K>& b) { return Pack<D, K>(a) op b; }
WIP_PACK_COMPARISON(<)
WIP_PACK_COMPARISON(>)
#undef WIP_PACK_COMPARISON

// The lane functions of step_rule.h and the flow's (found by argument-dependent lookup).
template <class D, int K>
inline Pack<D, K> Abs(const Pack<D, K>& a) {
  return Pack<D, K>::Map([&](int j) { return hn::Abs(a.v[j]); });
}
template <class D, int K>
inline Pack<D, K> IfThenElse(const PackMask<D, K>& m, const Pack<D, K>& a, const Pack<D, K>& b) {
  return Pack<D, K>::Map([&](int j) { return hn::IfThenElse(m.m[j], a.v[j], b.v[j]); });
}
// x^p = exp(p log x), x > 0 (the step rule's error ratio, floored at 5^-5 where it grows dt).
template <class D, int K>
inline Pack<D, K> Pow(const Pack<D, K>& x, const Pack<D, K>& p) {
  return Pack<D, K>::Map([&](int j) { return hn::Exp(D(), hn::Mul(hn::Log(D(), x.v[j]), p.v[j])); });
}
template <class D, int K>
inline PackMask<D, K> And(const PackMask<D, K>& a, const PackMask<D, K>& b) {
  return PackMask<D, K>::Map([&](int j) { return hn::And(a.m[j], b.m[j]); });
}
template <class D, int K>
inline PackMask<D, K> Or(const PackMask<D, K>& a, const PackMask<D, K>& b) {
  return PackMask<D, K>::Map([&](int j) { return hn::Or(a.m[j], b.m[j]); });
}
template <class D, int K>
inline PackMask<D, K> Not(const PackMask<D, K>& a) {
  return PackMask<D, K>::Map([&](int j) { return hn::Not(a.m[j]); });
}
template <class D, int K>
inline bool AnyTrue(const PackMask<D, K>& a) {
  bool any = false;
  for (int j = 0; j < K; ++j) any |= !hn::AllFalse(D(), a.m[j]);
  return any;
}
template <class D, int K>
inline Pack<D, K> sin(const Pack<D, K>& x) {
  return Pack<D, K>::Map([&](int j) { return hn::Sin(D(), x.v[j]); });
}
template <class D, int K>
inline Pack<D, K> cos(const Pack<D, K>& x) {
  return Pack<D, K>::Map([&](int j) { return hn::Cos(D(), x.v[j]); });
}
// control.h's torque limit: h clamped to [-limit, limit], NaN kept.
template <class D, int K>
inline Pack<D, K> Saturate(const Pack<D, K>& h, double limit) {
  const auto hi = hn::Set(D(), limit), lo = hn::Set(D(), -limit);
  return Pack<D, K>::Map([&](int j) {
    return hn::IfThenElse(h.v[j] > hi, hi, hn::IfThenElse(h.v[j] < lo, lo, h.v[j]));
  });
}

// Vectors a pack: four with AVX-512's 32 registers, two elsewhere. W1 (200 x 200, one thread)
// took 177-197 ms with two and 167-175 ms with four on AVX-512; 286-301 ms with two and 500-548 ms
// with four on AVX2, whose 16 registers do not hold four packs of the stages (spills).
constexpr int kInterleave = (HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL) ? 4 : 2;
using Full = Pack<hn::ScalableTag<double>, kInterleave>;
using One = Pack<hn::CappedTag<double, 1>, 1>;

// The engine on full batches of lanes, or on one lane of the same instruction set.
WIP_ENSEMBLE_FLATTEN void ClassifyFull2(const Flow& f, const FateOptions& o,
                                        const std::array<double, 2>* c, size_t n, FateResult* out,
                                        std::vector<StepRecord>* trace) {
  ClassifyCells<Full, 2>(f, o, c, n, out, trace);
}
WIP_ENSEMBLE_FLATTEN void ClassifyFull3(const Flow& f, const FateOptions& o,
                                        const std::array<double, 2>* c, size_t n, FateResult* out,
                                        std::vector<StepRecord>* trace) {
  ClassifyCells<Full, 3>(f, o, c, n, out, trace);
}
WIP_ENSEMBLE_FLATTEN void ClassifyOne2(const Flow& f, const FateOptions& o,
                                       const std::array<double, 2>* c, size_t n, FateResult* out,
                                       std::vector<StepRecord>* trace) {
  ClassifyCells<One, 2>(f, o, c, n, out, trace);
}
WIP_ENSEMBLE_FLATTEN void ClassifyOne3(const Flow& f, const FateOptions& o,
                                       const std::array<double, 2>* c, size_t n, FateResult* out,
                                       std::vector<StepRecord>* trace) {
  ClassifyCells<One, 3>(f, o, c, n, out, trace);
}
// The engine under the digital law (sampled.h), on full batches of lanes.
WIP_ENSEMBLE_FLATTEN void ClassifySampledFull(const Flow& f, const LaneDigitalLaw& s,
                                              const FateOptions& o, const std::array<double, 2>* c,
                                              size_t n, FateResult* out) {
  ClassifySampledCells<Full>(f, s, o, c, n, out);
}
WIP_ENSEMBLE_FLATTEN void AlphaDdotLanes(const Flow& f, const std::array<double, 3>* states,
                                         size_t n, double* out) {
  constexpr int W = Full::kWidth;
  for (size_t i = 0; i < n; i += W) {
    alignas(64) double y[3][W] = {};
    alignas(64) double r[W];
    for (size_t j = 0; j < W && i + j < n; ++j)
      for (int k = 0; k < 3; ++k) y[k][j] = states[i + j][k];
    ReducedAlphaDdot(f, Full::Load(y[0]), Full::Load(y[1]), Full::Load(y[2])).Store(r);
    for (size_t j = 0; j < W && i + j < n; ++j) out[i + j] = r[j];
  }
}
int LaneCount() { return Full::kWidth; }

}  // namespace wip::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace wip {
namespace detail {
HWY_EXPORT(ClassifyFull2);
HWY_EXPORT(ClassifyFull3);
HWY_EXPORT(ClassifyOne2);
HWY_EXPORT(ClassifyOne3);
HWY_EXPORT(ClassifySampledFull);
HWY_EXPORT(AlphaDdotLanes);
HWY_EXPORT(LaneCount);

namespace {
// The straight path and the options of ClassifyInitialState.
void RequireEnsemble(const Model& model, const Controller& controller, const FateOptions& options) {
  options.Validate();
  controller.Validate();
  RequireIdealTorque(controller, "basin (ensemble)");  // the reduced flow: no motor
  if (!model.is_straight()) {  // ClassifyInitialState's refusal
    throw invalid_choice("surface", "basin classification needs a straight path: allowed " +
                                    FieldMention("surface", {"flat", "incline"}));
  }
}

// The best target the machine and the restriction (SetEnsembleTarget) allow.
int64_t ChosenTarget() {
  const int64_t supported = hwy::SupportedTargets() & HWY_TARGETS;
  return supported & -supported;  // the lowest bit is the best target
}
}  // namespace

std::vector<FateResult> ClassifyEnsembleTraced(const Model& model, const Controller& controller,
                                               const std::vector<std::array<double, 2>>& initial,
                                               const FateOptions& options, Batching batching,
                                               std::vector<StepRecord>* trace) {
  RequireEnsemble(model, controller, options);
  const Flow flow = Flow::Of(model, controller);
  const bool pid = controller.is_pid();
  std::vector<FateResult> out(initial.size());
  const auto* cells = initial.data();
  const size_t n = initial.size();
  switch (batching) {
    case Batching::kLanes:
      if (pid) HWY_DYNAMIC_DISPATCH(ClassifyFull3)(flow, options, cells, n, out.data(), trace);
      else HWY_DYNAMIC_DISPATCH(ClassifyFull2)(flow, options, cells, n, out.data(), trace);
      break;
    case Batching::kOneLane:
      if (pid) HWY_DYNAMIC_DISPATCH(ClassifyOne3)(flow, options, cells, n, out.data(), trace);
      else HWY_DYNAMIC_DISPATCH(ClassifyOne2)(flow, options, cells, n, out.data(), trace);
      break;
    case Batching::kLibm:
      if (pid) ClassifyCells<double, 3>(flow, options, cells, n, out.data(), trace);
      else ClassifyCells<double, 2>(flow, options, cells, n, out.data(), trace);
      break;
  }
  return out;
}

std::vector<double> EnsembleAlphaDdot(const Model& model, const Controller& controller,
                                      const std::vector<std::array<double, 3>>& states) {
  std::vector<double> out(states.size());
  HWY_DYNAMIC_DISPATCH(AlphaDdotLanes)(Flow::Of(model, controller), states.data(), states.size(),
                                       out.data());
  return out;
}

int LanesOfChosenTarget() { return HWY_DYNAMIC_DISPATCH(LaneCount)(); }

// The sampled engine on the best target's lanes (dispatched from here, in detail, where the
// static dispatch of a sanitizer build finds the target's namespace).
void ClassifySampledLanes(const Flow& flow, const LaneDigitalLaw& law, const FateOptions& options,
                          const std::array<double, 2>* cells, size_t n, FateResult* out) {
  HWY_DYNAMIC_DISPATCH(ClassifySampledFull)(flow, law, options, cells, n, out);
}

void SetEnsembleTarget(const std::string& name) {
  static constexpr std::pair<const char*, int64_t> kTargets[] = {
      {"avx512", HWY_AVX3}, {"avx2", HWY_AVX2}, {"sse4", HWY_SSE4}, {"ssse3", HWY_SSSE3},
      {"emu128", HWY_EMU128}, {"scalar", HWY_SCALAR}};
  static int64_t restriction = 0;  // the one in force (0: none)
  int64_t target = 0;
  for (const auto& [n, t] : kTargets) {
    if (name == n) target = t;
  }
  if (!name.empty() && target == 0) {
    throw invalid_argument("simd", "unknown instruction set '" + name + "': allowed avx512, avx2, sse4, ssse3, emu128, scalar");
  }
  hwy::SetSupportedTargetsForTest(0);  // the machine's own, to judge the name against
  if (target != 0 && !(hwy::SupportedTargets() & HWY_TARGETS & target)) {
    hwy::SetSupportedTargetsForTest(restriction);
    throw invalid_argument("simd", "instruction set " + name + " is not supported on this machine or build");
  }
  restriction = target;
  hwy::SetSupportedTargetsForTest(restriction);
}

}  // namespace detail

std::string_view ToString(Engine engine) { return NameIn(kEngineNames, engine); }

std::vector<FateResult> ClassifyEnsemble(const Model& model, const Controller& controller,
                                         const std::vector<std::array<double, 2>>& initial,
                                         const FateOptions& options, Engine engine) {
  return detail::ClassifyEnsembleTraced(
      model, controller, initial, options,
      engine == Engine::kSimd ? detail::Batching::kLanes : detail::Batching::kLibm, nullptr);
}

std::vector<FateResult> ClassifyEnsemble(const Model& model, const Controller& controller,
                                         const DigitalController& digital,
                                         const std::vector<std::array<double, 2>>& initial,
                                         const FateOptions& options, Engine engine) {
  if (digital.continuous()) return ClassifyEnsemble(model, controller, initial, options, engine);
  detail::RequireEnsemble(model, controller, options);
  digital.ValidateWith(controller.gains);
  const Flow flow = Flow::Of(model, controller);
  const detail::LaneDigitalLaw law = detail::LaneDigitalLaw::Of(controller, digital);
  std::vector<FateResult> out(initial.size());
  if (engine == Engine::kSimd) {
    detail::ClassifySampledLanes(flow, law, options, initial.data(), initial.size(), out.data());
  } else {
    detail::ClassifySampledCells<double>(flow, law, options, initial.data(), initial.size(),
                                         out.data());
  }
  return out;
}

std::string EnsembleTarget() { return hwy::TargetName(detail::ChosenTarget()); }

int EnsembleLanes() { return detail::LanesOfChosenTarget(); }

}  // namespace wip
#endif  // HWY_ONCE
