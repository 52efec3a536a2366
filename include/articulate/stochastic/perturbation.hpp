#pragma once
// Perturbation of APF particles ("perturb samples in {X^k}", thesis Fig. 6.3). The noise
// shrinks with the layer so that early layers explore and late layers refine, and it has
// one scale per dimension because the state mixes units (the ch. 6 arm model has angles
// in radians and limb lengths in metres).

#include <articulate/core/error.hpp>
#include <articulate/core/random.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>

namespace articulate {

/// What the APF passes a perturbation for one particle.
struct perturbation_context {
  std::size_t layer = 0;   ///< 0-based layer index
  std::size_t layers = 0;  ///< the layer budget
};

/// Independent Gaussian noise on each coordinate of an Eigen vector state:
/// x_d += N(0, (sigma_d * decay^layer)^2).
struct gaussian_perturbation {
  /// Per-dimension standard deviation at layer 0, in each coordinate's own unit; no
  /// default (must be set, with the state's dimension), each entry in [0, inf).
  Eigen::VectorXd sigma;
  /// Factor applied to sigma per layer: dimensionless, default sqrt(0.5), range (0, inf)
  /// (below 1 to shrink). sqrt(0.5): the noise variance halves per layer,
  /// the same ratio as the default survival rate (Deutscher et al. 2000 shrink the
  /// diffusion as the particles concentrate; the thesis gives no value).
  double decay = 0.7071067811865476;
  /// Probability that a coordinate is perturbed at all: default 1 (every coordinate, the
  /// plain diffusion), range (0, 1]. Values below 1 move a few coordinates per particle,
  /// so a good value in one coordinate is not destroyed by noise in the others; this
  /// helps on separable or nearly separable objectives, and an arm model is close to that
  /// (each joint angle moves its own limb).
  double coordinate_probability = 1.0;

  void validate(Eigen::Index dimension) const {
    constexpr const char* where = "articulate::gaussian_perturbation";
    require(sigma.size() == dimension, where, "sigma", "must have the state's dimension",
            sigma.size());
    for (Eigen::Index d = 0; d < sigma.size(); ++d)
      require(std::isfinite(sigma[d]) && sigma[d] >= 0.0, where, "sigma", "must be finite and >= 0",
              sigma[d]);
    require(std::isfinite(decay) && decay > 0.0, where, "decay", "must be finite and > 0", decay);
    require(coordinate_probability > 0.0 && coordinate_probability <= 1.0, where,
            "coordinate_probability", "must be in (0, 1]", coordinate_probability);
  }

  template <class Vector, bit_engine G>
  void operator()(Vector& x, const perturbation_context& ctx, G& engine) const {
    const double scale = std::pow(decay, static_cast<double>(ctx.layer));
    if (coordinate_probability >= 1.0) {
      for (Eigen::Index d = 0; d < sigma.size(); ++d) x[d] += scale * sigma[d] * normal(engine);
      return;
    }
    for (Eigen::Index d = 0; d < sigma.size(); ++d)
      if (uniform01(engine) < coordinate_probability) x[d] += scale * sigma[d] * normal(engine);
  }
};

/// A perturbation changes one particle in place, drawing from the particle's own stream.
template <class P, class State>
concept perturbation =
    requires(const P& p, State& x, const perturbation_context& c, random_engine& g) { p(x, c, g); };

static_assert(perturbation<gaussian_perturbation, Eigen::VectorXd>);
static_assert(!perturbation<int, Eigen::VectorXd>);

}  // namespace articulate
