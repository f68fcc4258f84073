#include <deal.II/base/numbers.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/lac/vector.h>

#include <livebridge/young_laplace.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace livebridge
{
  using dealii::numbers::PI;

  namespace
  {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();

    /**
     * State along the half meridian: r, z, psi, half volume, half area and
     * the antisymmetric Jacobi field f with its derivative g.
     */
    using State = std::array<double, 7>;

    State
    rhs(const State &y, const double P)
    {
      const double r = y[0], psi = y[2];
      const double c = std::cos(psi), s = std::sin(psi);
      const double k_phi = s / r, k_m = P - k_phi;
      return {c,
              s,
              k_m,
              PI * r * r * s,
              2.0 * PI * r,
              y[6],
              -(c / r) * y[6] - (k_m * k_m + k_phi * k_phi) * y[5]};
    }
  } // namespace

  struct YoungLaplaceBridge::Shot
  {
    State               end{};
    bool                ok = false;
    std::vector<double> r, z, psi;
  };

  double
  BridgeProfile::meridional_curvature(const unsigned int i) const
  {
    return P - std::sin(psi[i]) / r[i];
  }

  std::vector<std::array<double, 2>>
  BridgeProfile::contour() const
  {
    std::vector<std::array<double, 2>> points;
    for (std::size_t i = r.size(); i-- > 1;)
      points.push_back({r[i], -z[i]});
    for (std::size_t i = 0; i < r.size(); ++i)
      points.push_back({r[i], z[i]});
    return points;
  }

  YoungLaplaceBridge::YoungLaplaceBridge(const double       plate_gap,
                                         const double       contact_angle,
                                         const unsigned int n_steps)
      : b(plate_gap)
      , theta(contact_angle)
      , n_steps(n_steps)
  {
    if (!(plate_gap > 0) || !(contact_angle > 0 && contact_angle < PI))
      throw std::invalid_argument("YoungLaplaceBridge: need b > 0 and "
                                  "0 < theta < pi");
  }

  // Classical RK4 with a fixed number of steps: the end state is then a
  // smooth function of (R1, P, L), which Newton's method needs. The state
  // is 7 doubles and this loop is the hot spot of the quasi-static level.
  YoungLaplaceBridge::Shot
  YoungLaplaceBridge::shoot(const double R1,
                            const double P,
                            const double L,
                            const bool   keep_nodes) const
  {
    Shot  shot;
    State y{R1, 0.0, 0.5 * PI, 0.0, 0.0, 0.0, 1.0};
    if (!(R1 > 0) || !(L > 0))
      return shot;
    const double h = L / n_steps;
    if (keep_nodes)
      {
        shot.r.reserve(n_steps + 1);
        shot.z.reserve(n_steps + 1);
        shot.psi.reserve(n_steps + 1);
      }
    const auto store = [&]() {
      if (keep_nodes)
        {
          shot.r.push_back(y[0]);
          shot.z.push_back(y[1]);
          shot.psi.push_back(y[2]);
        }
    };
    store();
    for (unsigned int step = 0; step < n_steps; ++step)
      {
        State      k1  = rhs(y, P), tmp;
        const auto add = [&](const State &k, const double a) {
          for (unsigned int c = 0; c < 7; ++c)
            tmp[c] = y[c] + a * k[c];
          return tmp;
        };
        const State k2 = rhs(add(k1, 0.5 * h), P);
        const State k3 = rhs(add(k2, 0.5 * h), P);
        const State k4 = rhs(add(k3, h), P);
        for (unsigned int c = 0; c < 7; ++c)
          y[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
        if (!(y[0] > 1e-9 * b))
          return shot;
        store();
      }
    shot.end = y;
    shot.ok  = true;
    return shot;
  }

  BridgeProfile
  YoungLaplaceBridge::make_profile(const Shot  &shot,
                                   const double R1,
                                   const double P,
                                   const double L) const
  {
    BridgeProfile p;
    p.R1             = R1;
    p.P              = P;
    p.L              = L;
    p.volume         = 2.0 * shot.end[3];
    p.free_area      = 2.0 * shot.end[4];
    p.contact_radius = shot.end[0];
    p.r              = shot.r;
    p.z              = shot.z;
    p.psi            = shot.psi;
    p.neck_radius    = *std::min_element(p.r.begin(), p.r.end());
    return p;
  }

  // Newton on the scaled unknowns (R1, P, L) / half-gap with a central
  // finite-difference Jacobian and backtracking. With fix_volume = false,
  // R1 is held and only (P, L) are solved for.
  BridgeProfile
  YoungLaplaceBridge::newton(double       R1,
                             double       P,
                             double       L,
                             const bool   fix_volume,
                             const double V,
                             const double angle) const
  {
    const double          a = 0.5 * b; // length scale
    const unsigned int    n = fix_volume ? 3 : 2;
    std::array<double, 3> x{R1 / a, P * a, L / a};
    const auto            residual = [&](const std::array<double, 3> &u) {
      const Shot            shot = shoot(u[0] * a, u[1] / a, u[2] * a, false);
      std::array<double, 3> F{nan, nan, nan};
      if (!shot.ok)
        return F;
      F[0] = shot.end[1] / a - 1.0;
      F[1] = shot.end[2] - angle;
      F[2] = fix_volume ? 2.0 * shot.end[3] / V - 1.0 : 0.0;
      return F;
    };
    const auto norm = [n](const std::array<double, 3> &F) {
      double s = 0;
      for (unsigned int i = 0; i < n; ++i)
        s += F[i] * F[i];
      return std::isfinite(s) ? std::sqrt(s)
                              : std::numeric_limits<double>::infinity();
    };
    // Unknowns: (R1, P, L) when the volume is fixed, else (P, L).
    const unsigned int first = fix_volume ? 0 : 1;

    // The Jacobian of the last solve is reused (chord iterations) while it
    // contracts the residual fast enough; along a quasi-static evolution
    // consecutive solves are close, so most need no new Jacobian.
    auto                 &cache = jacobian_cache[fix_volume ? 1 : 0];
    std::array<double, 3> F     = residual(x);
    if (!std::isfinite(norm(F)))
      throw std::runtime_error("Young-Laplace shooting: initial guess fails");
    bool fresh = false;
    for (unsigned int it = 0; it < 60 && norm(F) > 1e-13; ++it)
      {
        if (!cache.valid)
          {
            cache.J.reinit(n, n);
            for (unsigned int j = 0; j < n; ++j)
              {
                const double h  = 1e-6 * std::max(1.0, std::abs(x[first + j]));
                auto         xp = x, xm = x;
                xp[first + j] += h;
                xm[first + j] -= h;
                const auto Fp = residual(xp), Fm = residual(xm);
                for (unsigned int i = 0; i < n; ++i)
                  cache.J(i, j) = (Fp[i] - Fm[i]) / (2 * h);
              }
            cache.J.compute_lu_factorization();
            cache.valid = true;
            fresh       = true;
          }
        dealii::Vector<double> step(n);
        for (unsigned int i = 0; i < n; ++i)
          step(i) = -F[i];
        cache.J.solve(step);
        double damping  = 1.0;
        bool   accepted = false;
        for (; damping >= 1e-6; damping *= 0.5)
          {
            auto x_new = x;
            for (unsigned int j = 0; j < n; ++j)
              x_new[first + j] += damping * step(j);
            const auto F_new = residual(x_new);
            if (norm(F_new) < (1.0 - 1e-4 * damping) * norm(F) ||
                norm(F_new) < 1e-13)
              {
                // A stale Jacobian that contracts slowly is replaced.
                if (!fresh && norm(F_new) > 0.25 * norm(F))
                  cache.valid = false;
                x        = x_new;
                F        = F_new;
                accepted = true;
                break;
              }
            if (!fresh)
              break; // retry with a fresh Jacobian before damping
          }
        if (!accepted)
          {
            // no descent with a fresh Jacobian: round-off (accept if the
            // residual is within the tolerance below) or a real stall
            if (fresh && norm(F) <= 1e-11)
              break;
            if (fresh)
              throw std::runtime_error(
                "Young-Laplace shooting: Newton stalled at |F| = " +
                std::to_string(norm(F)));
            cache.valid = false;
          }
        fresh = false;
      }
    if (!(norm(F) <= 1e-11))
      throw std::runtime_error("Young-Laplace shooting did not converge");
    const Shot shot = shoot(x[0] * a, x[1] / a, x[2] * a, true);
    return make_profile(shot, x[0] * a, x[1] / a, x[2] * a);
  }

  BridgeProfile
  YoungLaplaceBridge::continue_in_angle(double       R1,
                                        double       P,
                                        double       L,
                                        const bool   fix_volume,
                                        const double V) const
  {
    // From the cylinder (theta = 90°) to theta in angle steps of at most
    // 5°, halved whenever Newton fails.
    double        angle = 0.5 * PI, step = (theta - angle);
    const double  max_step = PI / 36;
    BridgeProfile p;
    bool          done = false;
    if (std::abs(step) > max_step)
      step = std::copysign(max_step, step);
    while (!done)
      {
        const double target =
          std::abs(theta - angle) <= std::abs(step) ? theta : angle + step;
        try
          {
            p     = newton(R1, P, L, fix_volume, V, target);
            angle = target;
            R1    = p.R1;
            P     = p.P;
            L     = p.L;
            done  = (target == theta);
          }
        catch (const std::runtime_error &)
          {
            step *= 0.5;
            if (std::abs(step) < 1e-4)
              throw;
          }
      }
    return p;
  }

  BridgeProfile
  YoungLaplaceBridge::solve_for_midplane_radius(const double R1) const
  {
    return continue_in_angle(R1, 1.0 / R1, 0.5 * b, false, 0.0);
  }

  BridgeProfile
  YoungLaplaceBridge::solve_for_midplane_radius(const double         R1,
                                                const BridgeProfile &g) const
  {
    return newton(R1, g.P, g.L, false, 0.0, theta);
  }

  BridgeProfile
  YoungLaplaceBridge::solve_for_volume(const double V) const
  {
    const double R1 = std::sqrt(V / (PI * b));
    return continue_in_angle(R1, 1.0 / R1, 0.5 * b, true, V);
  }

  BridgeProfile
  YoungLaplaceBridge::solve_for_volume(const double         V,
                                       const BridgeProfile &g) const
  {
    return newton(g.R1, g.P, g.L, true, V, theta);
  }

  double
  YoungLaplaceBridge::antisymmetric_indicator(const BridgeProfile &p) const
  {
    const Shot   shot = shoot(p.R1, p.P, p.L, false);
    const double f = shot.end[5], g = shot.end[6];
    const double r = shot.end[0], psi = shot.end[2];
    const double k_m = p.P - std::sin(psi) / r;
    return g - k_m * std::cos(theta) / std::sin(theta) * f;
  }

  double
  YoungLaplaceBridge::lowest_eigenvalue(const BridgeProfile &p,
                                        const bool           symmetric,
                                        const unsigned int   n_elements) const
  {
    // Profile quantities at arc length s by linear interpolation of nodes.
    const unsigned int N  = p.r.size() - 1;
    const auto         at = [&](const std::vector<double> &v, const double s) {
      const double       x = std::clamp(s / p.L * N, 0.0, double(N));
      const unsigned int i = std::min<unsigned int>(N - 1, std::floor(x));
      return v[i] + (x - i) * (v[i + 1] - v[i]);
    };
    const unsigned int         n_nodes = n_elements + 1;
    const double               h       = p.L / n_elements;
    dealii::FullMatrix<double> K(n_nodes, n_nodes), M(n_nodes, n_nodes);
    dealii::Vector<double>     c(n_nodes);
    const double               gauss[2] = {0.5 - 0.5 / std::sqrt(3.0),
                                           0.5 + 0.5 / std::sqrt(3.0)};
    for (unsigned int e = 0; e < n_elements; ++e)
      for (const double xi : gauss)
        {
          const double s     = (e + xi) * h;
          const double r     = at(p.r, s);
          const double psi   = at(p.psi, s);
          const double k_phi = std::sin(psi) / r, k_m = p.P - k_phi;
          const double B2     = k_m * k_m + k_phi * k_phi;
          const double w      = 0.5 * h * r; // weight times r
          const double phi[2] = {1.0 - xi, xi}, dphi[2] = {-1.0 / h, 1.0 / h};
          for (unsigned int i = 0; i < 2; ++i)
            {
              c(e + i) += w * phi[i];
              for (unsigned int j = 0; j < 2; ++j)
                {
                  K(e + i, e + j) +=
                    w * (dphi[i] * dphi[j] - B2 * phi[i] * phi[j]);
                  M(e + i, e + j) += w * phi[i] * phi[j];
                }
            }
        }
    // Contact-line term of the second variation.
    const double k_m_end = p.P - std::sin(p.psi.back()) / p.r.back();
    K(n_elements, n_elements) -=
      k_m_end * std::cos(theta) / std::sin(theta) * p.r.back();

    // Basis Z of the admissible space: antisymmetric f vanish at s = 0;
    // symmetric f satisfy c.f = 0 (fixed volume), eliminated through the
    // node with the largest |c_j|.
    const unsigned int         m = n_nodes - 1;
    dealii::FullMatrix<double> Z(n_nodes, m);
    if (symmetric)
      {
        unsigned int j = 0;
        for (unsigned int i = 0; i < n_nodes; ++i)
          if (std::abs(c(i)) > std::abs(c(j)))
            j = i;
        for (unsigned int i = 0, col = 0; i < n_nodes; ++i)
          if (i != j)
            {
              Z(i, col) = 1.0;
              Z(j, col) = -c(i) / c(j);
              ++col;
            }
      }
    else
      for (unsigned int i = 1; i < n_nodes; ++i)
        Z(i, i - 1) = 1.0;

    dealii::FullMatrix<double> Kz(m, m), Mz(m, m);
    Kz.triple_product(K, Z, Z, true, false);
    Mz.triple_product(M, Z, Z, true, false);
    dealii::LAPACKFullMatrix<double> A(m, m), B(m, m);
    A = Kz;
    B = Mz;
    std::vector<dealii::Vector<double>> vectors(m, dealii::Vector<double>(m));
    A.compute_generalized_eigenvalues_symmetric(B, vectors);
    double lowest = std::numeric_limits<double>::infinity();
    for (unsigned int i = 0; i < m; ++i)
      lowest = std::min(lowest, A.eigenvalue(i).real());
    return lowest;
  }

  StabilityLimit
  YoungLaplaceBridge::stability_limit(const BridgeProfile &start) const
  {
    // March R1 down the family and watch two functions of R1 whose sign
    // changes mark a zero eigenvalue of the second variation: dV/dR1
    // (symmetric mode, at a fold of V) and the antisymmetric indicator.
    // Whichever changes sign first (largest R1) is the limit.
    BridgeProfile guess = start;
    const auto    at    = [&](const double R) {
      guess = solve_for_midplane_radius(R, guess);
      return guess;
    };
    const auto volume_slope = [&](const double R) {
      const double delta   = 1e-5 * R;
      const double V_plus  = at(R + delta).volume;
      const double V_minus = at(R - delta).volume;
      at(R);
      return (V_plus - V_minus) / (2 * delta);
    };
    const auto antisymmetric = [&](const double R) {
      return antisymmetric_indicator(at(R));
    };
    // Illinois-type regula falsi between R values with opposite signs.
    const auto root =
      [&](const auto &f, double lo, double hi, double f_lo, double f_hi) {
        for (unsigned int it = 0; it < 200 && std::abs(hi - lo) > 1e-11 * b;
             ++it)
          {
            double R = (f_lo * hi - f_hi * lo) / (f_lo - f_hi);
            if (!(R > std::min(lo, hi) && R < std::max(lo, hi)) || it % 4 == 3)
              R = 0.5 * (lo + hi);
            const double f_R = f(R);
            if (f_R * f_lo > 0)
              {
                lo   = R;
                f_lo = f_R;
              }
            else
              {
                hi   = R;
                f_hi = f_R;
              }
          }
        return 0.5 * (lo + hi);
      };

    // Steps of 1 % of R1 (geometric: a flat bridge, R1 >> b, reaches its
    // limit R1 ~ b/pi in a few hundred steps), halved where Newton fails
    // (strongly non-wetting bridges bend sharply near the plates) and grown
    // back after each success.
    const double   max_step = 0.01, min_step = 1e-7;
    double         step    = max_step;
    double         R_prev  = start.R1;
    double         a_prev  = antisymmetric(R_prev);
    double         d_prev  = volume_slope(R_prev);
    BridgeProfile  at_prev = guess;
    StabilityLimit limit;
    if (d_prev <= 0)
      throw std::runtime_error("stability_limit: start is not on the "
                               "stable branch (dV/dR1 <= 0)");
    for (unsigned int i = 1;; ++i)
      {
        const double R = R_prev * (1 - step);
        if (R <= 1e-3 * b || i > 20000)
          throw std::runtime_error("stability limit not found");
        double a = 0, d = 0;
        try
          {
            a = antisymmetric(R);
            d = volume_slope(R);
          }
        catch (const std::runtime_error &)
          {
            guess = at_prev;
            step *= 0.5;
            if (step < min_step)
              throw;
            continue;
          }
        step                  = std::min(max_step, 1.5 * step);
        const bool anti_event = a * a_prev <= 0;
        const bool fold_event = d * d_prev <= 0;
        if (anti_event || fold_event)
          {
            double R_anti = -1, R_fold = -1;
            if (anti_event)
              {
                guess  = at_prev;
                R_anti = root(antisymmetric, R_prev, R, a_prev, a);
              }
            if (fold_event)
              {
                guess  = at_prev;
                R_fold = root(volume_slope, R_prev, R, d_prev, d);
              }
            limit.mode    = R_fold > R_anti ? "fold" : "antisymmetric";
            guess         = at_prev;
            limit.profile = at(std::max(R_fold, R_anti));
            break;
          }
        R_prev  = R;
        a_prev  = a;
        d_prev  = d;
        at_prev = guess;
      }
    limit.volume = limit.profile.volume;
    limit.R1     = limit.profile.R1;
    return limit;
  }
} // namespace livebridge
