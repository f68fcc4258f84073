// The time schemes of the Cahn-Hilliard core on a smooth spinodal evolution
// (fixed mesh, fixed steps): each converges in dt at its order to the same
// semi-discrete solution; explicit Euler fails cleanly (a reason, no crash)
// beyond its step limit; the energy-stable schemes keep F decreasing at a
// step 100 times that limit.
#include <deal.II/base/function.h>
#include <deal.II/base/numbers.h>

#include <livebridge/phase_field/cahn_hilliard.h>
#include <livebridge/phase_field/ida_stepper.h>
#include <livebridge/phase_field/time_scheme.h>

#include <gtest/gtest.h>

#include "pf_test_tools.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
  using namespace dealii;
  using livebridge::phase_field::CahnHilliard;
  using livebridge::phase_field::CahnHilliardSettings;
  using livebridge::phase_field::create_time_scheme;
  using Vector = CahnHilliard<2>::Vector;

  /** 1/2 + 0.2 cos(pi x) cos(pi (z + 1/2)) + 0.05 cos(3 pi x): two modes,
   *  both with zero normal derivative on the slab [-1,1] x [-1/2,1/2]. */
  class Initial : public Function<2>
  {
  public:
    double
    value(const Point<2> &p, const unsigned int = 0) const override
    {
      const double pi = numbers::PI;
      return 0.5 + 0.2 * std::cos(pi * p[0]) * std::cos(pi * (p[1] + 0.5)) +
             0.05 * std::cos(3 * pi * p[0]);
    }
  };

  CahnHilliardSettings
  settings()
  {
    CahnHilliardSettings s;
    s.axisymmetric  = false;
    s.plate_gap     = 1.0;
    s.domain_radius = 1.0;
    s.min_level = s.max_level = 2;
    s.energy = std::make_shared<livebridge::phase_field::GenericDoubleWell>(
      1.0, 1e-3, 0, 1);
    s.mobility.constant = 1.0;
    s.degree            = 1;
    s.newton_tolerance  = 1e-12;
    s.max_newton        = 20;
    return s;
  }

  struct SchemeRun
  {
    Vector              solution;
    bool                completed = false;
    std::string         failure;
    std::vector<double> energies;
  };

  /** n_steps fixed steps of the named scheme to t_end. */
  SchemeRun
  evolve(const std::string &scheme_name,
         const unsigned int n_steps,
         const double       t_end)
  {
    CahnHilliard<2> ch(MPI_COMM_WORLD, settings());
    ch.make_mesh();
    ch.set_initial_condition(Initial());
    const auto   scheme = create_time_scheme(scheme_name);
    const double dt     = t_end / n_steps;
    SchemeRun    run;
    run.energies.push_back(ch.energy());
    for (unsigned int k = 0; k < n_steps; ++k)
      {
        const auto info = ch.step(dt, *scheme);
        if (!info.converged)
          {
            run.failure = info.failure;
            return run;
          }
        scheme->accept(dt);
        run.energies.push_back(ch.energy());
      }
    run.completed = true;
    run.solution.reinit(ch.get_dof_handler().locally_owned_dofs(),
                        MPI_COMM_WORLD);
    run.solution = ch.current_solution();
    return run;
  }

  double
  distance(const Vector &a, const Vector &b)
  {
    Vector d(a);
    d -= b;
    return d.l2_norm() / std::sqrt(static_cast<double>(d.size()));
  }

  const double t_end = 0.02;

  /** The semi-discrete solution at t_end: BDF2 with 6400 steps. */
  const Vector &
  reference()
  {
    static const SchemeRun run = evolve("bdf2", 6400, t_end);
    return run.solution;
  }

  void
  check_order(const std::string &scheme, const double order)
  {
    std::vector<double> e;
    for (const unsigned int n : {100u, 200u, 400u})
      {
        const SchemeRun run = evolve(scheme, n, t_end);
        ASSERT_TRUE(run.completed) << scheme << ": " << run.failure;
        e.push_back(distance(run.solution, reference()));
      }
    const double p = std::log2(e[1] / e[2]);
    std::cout << scheme << ": errors " << e[0] << ' ' << e[1] << ' ' << e[2]
              << ", order " << p << std::endl;
    EXPECT_GT(p, order - 0.15);
    EXPECT_LT(p, order + 0.3);
  }
} // namespace

TEST(TimeSchemes, ImplicitEulerIsFirstOrder)
{
  check_order("implicit", 1);
}
TEST(TimeSchemes, ConvexSplittingIsFirstOrder)
{
  check_order("convex splitting", 1);
}
TEST(TimeSchemes, BDF2IsSecondOrder)
{
  check_order("bdf2", 2);
}
TEST(TimeSchemes, ExplicitEulerIsFirstOrder)
{
  check_order("explicit euler", 1);
}
TEST(TimeSchemes, StabilisedLinearIsFirstOrder)
{
  check_order("stabilised linear", 1);
}

// Explicit Euler's limit on this mesh, located by doubling dt until a run
// of 200 steps fails; beyond it the run stops with a reason. The
// energy-stable schemes, at 100 times that step, decrease F at every step.
TEST(TimeSchemes, ExplicitEulerFailsCleanlyAndStableSchemesDoNot)
{
  double stable = 0, unstable = 0;
  for (double dt = 1e-5; dt < 1; dt *= 2)
    {
      const SchemeRun run = evolve("explicit euler", 200, 200 * dt);
      if (run.completed)
        stable = dt;
      else
        {
          unstable = dt;
          EXPECT_NE(run.failure.find("diverged"), std::string::npos)
            << run.failure;
          break;
        }
    }
  std::cout << "explicit Euler: stable at dt = " << stable
            << ", fails at dt = " << unstable << std::endl;
  ASSERT_GT(unstable, 0);
  for (const std::string scheme : {"convex splitting", "stabilised linear"})
    {
      const SchemeRun run = evolve(scheme, 50, 50 * 100 * unstable);
      ASSERT_TRUE(run.completed) << scheme << ": " << run.failure;
      double largest_rise = -1e300;
      for (std::size_t k = 1; k < run.energies.size(); ++k)
        largest_rise =
          std::max(largest_rise, run.energies[k] - run.energies[k - 1]);
      std::cout << scheme << " at dt = " << 100 * unstable
                << ": largest F^{n+1} - F^n = " << largest_rise << ", F "
                << run.energies.front() << " -> " << run.energies.back()
                << std::endl;
      EXPECT_LT(largest_rise, 1e-12 * std::abs(run.energies.front()));
      EXPECT_LT(run.energies.back(), run.energies.front());
    }
}

// Initial = Minimum = Maximum time step: every step has that size whatever
// the error estimate says (PFHub 1b at Q1 on 16 x 16 cells, where the error
// control alone would cut the step), and explicit Euler beyond its limit
// ends the run with status "failed" and a reason instead of cutting dt.
TEST(TimeSchemes, FixedStepsStayFixed)
{
  const std::vector<std::string> coarse = {"Phase field/Degree=1",
                                           "Phase field/Linear solver=direct",
                                           "Mesh/Min level=3",
                                           "Mesh/Max level=3",
                                           "Phase field/Time stepping/"
                                           "Tolerance=1e-6",
                                           "Time/End time=10",
                                           "Output/Interval=2"};
  const auto fixed = [&](const std::string &scheme, const double dt) {
    auto sets = coarse;
    for (const char *name : {"Initial", "Minimum", "Maximum"})
      sets.push_back("Phase field/Time stepping/" + std::string(name) +
                     " time step=" + std::to_string(dt));
    sets.push_back("Phase field/Time stepping/Scheme=" + scheme);
    return sets;
  };
  const auto implicit = pf_test::run_scene("pfhub_bm1b.prm",
                                           fixed("implicit", 0.5),
                                           "fixed_steps_implicit");
  EXPECT_EQ(implicit.result.steps, 20);
  EXPECT_TRUE(implicit.result.failure_reason.empty());
  for (std::size_t k = 1; k < implicit.records.size(); ++k)
    ASSERT_TRUE(implicit.records[k].dt_h &&
                std::abs(*implicit.records[k].dt_h - 0.5) < 1e-12)
      << "row " << k;
  // 16 x 16 cells: explicit Euler's limit is about 1.4 (docs/numerics.md)
  // (an instability from round-off needs many steps to show: 200 of them)
  auto explicit_sets = fixed("explicit euler", 5.0);
  explicit_sets.push_back("Time/End time=1000");
  explicit_sets.push_back("Output/Interval=100");
  EXPECT_THROW(pf_test::run_scene("pfhub_bm1b.prm",
                                  explicit_sets,
                                  "fixed_steps_explicit"),
               std::runtime_error);
  std::ifstream     summary("output/fixed_steps_explicit/summary.json");
  std::stringstream text;
  text << summary.rdbuf();
  EXPECT_NE(text.str().find("\"status\": \"failed\""), std::string::npos)
    << text.str();
  EXPECT_NE(text.str().find("diverged"), std::string::npos) << text.str();
}

// SUNDIALS IDA on the same evolution: its error against the semi-discrete
// solution falls as its tolerance falls, the phi equation keeps int phi,
// and at its tightest tolerance its variable order beats fixed-step BDF2
// with as many steps.
TEST(TimeSchemes, IdaConvergesWithItsTolerance)
{
  std::vector<double> errors;
  unsigned long long  steps = 0;
  for (const double tolerance : {1e-3, 1e-5, 1e-7})
    {
      CahnHilliard<2> ch(MPI_COMM_WORLD, settings());
      ch.make_mesh();
      ch.set_initial_condition(Initial());
      const double                                  volume = ch.volume();
      livebridge::phase_field::PhaseFieldParameters p;
      p.tolerance  = tolerance;
      p.initial_dt = 1e-5;
      p.min_dt     = 1e-14;
      p.max_newton = 10;
      livebridge::phase_field::IdaStepper<2> ida(p, ch);
      // two stops, so the restart from the consistent state is exercised
      ASSERT_NO_THROW(ida.advance(0, t_end / 2));
      ASSERT_NO_THROW(ida.advance(t_end / 2, t_end / 2));
      CahnHilliard<2>::Vector solution(
        ch.get_dof_handler().locally_owned_dofs(), MPI_COMM_WORLD);
      solution = ch.current_solution();
      errors.push_back(distance(solution, reference()));
      EXPECT_NEAR(ch.volume(), volume, 1e-12 * std::abs(volume));
      steps = ida.statistics().steps;
      EXPECT_GT(steps, 0u);
      std::cout << "ida, tolerance " << tolerance << ": error " << errors.back()
                << ", " << ida.statistics().steps << " steps, "
                << ida.statistics().newton_iterations << " Newton iterations"
                << std::endl;
    }
  EXPECT_LT(errors[1], errors[0] / 10);
  EXPECT_LT(errors[2], errors[1] / 10);
  const SchemeRun bdf2 = evolve("bdf2", steps, t_end);
  ASSERT_TRUE(bdf2.completed) << bdf2.failure;
  const double bdf2_error = distance(bdf2.solution, reference());
  std::cout << "bdf2 with " << steps << " steps: error " << bdf2_error
            << std::endl;
  EXPECT_LT(errors[2], bdf2_error);
}
