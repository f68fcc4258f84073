#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <livebridge/observables.h>

#include <cmath>

namespace livebridge
{
  double
  fitted_slope(const std::vector<double> &t, const std::vector<double> &y)
  {
    const double n  = t.size();
    double       st = 0, sy = 0, stt = 0, sty = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      {
        st += t[i];
        sy += y[i];
        stt += t[i] * t[i];
        sty += t[i] * y[i];
      }
    return (n * sty - st * sy) / (n * stt - st * st);
  }

  std::optional<double>
  thinning_velocity(const std::vector<ObservableRecord> &records,
                    const RunResult                     &result)
  {
    const double        t_max = result.ruptured ? 0.5 * result.t_rupture
                                                : std::numeric_limits<double>::max();
    std::vector<double> t, R;
    for (const auto &r : records)
      if (r.R1_um && r.t_h <= t_max * (1 + 1e-12))
        {
          t.push_back(r.t_h);
          R.push_back(*r.R1_um);
        }
    if (t.size() < 2 || t.back() <= t.front())
      return {};
    return fitted_slope(t, R);
  }

  std::optional<double>
  radius_before_rupture(const std::vector<ObservableRecord> &records,
                        const RunResult                     &result,
                        const double                         lead)
  {
    if (!result.ruptured)
      return {};
    const double t_star = result.t_rupture - lead;
    for (std::size_t i = 1; i < records.size(); ++i)
      {
        const auto &a = records[i - 1], &b = records[i];
        if (a.t_h <= t_star && t_star <= b.t_h && a.R1_um && b.R1_um)
          {
            const double w =
              (b.t_h > a.t_h) ? (t_star - a.t_h) / (b.t_h - a.t_h) : 0;
            return (1 - w) * *a.R1_um + w * *b.R1_um;
          }
      }
    return {};
  }

  FittedCircle
  fit_circle(const std::vector<std::array<double, 2>> &points)
  {
    // Normal equations of the linear least-squares problem for (D, E, F),
    // on coordinates shifted to the centroid and scaled for conditioning.
    FittedCircle circle;
    if (points.size() < 3)
      return circle;
    double cx = 0, cy = 0;
    for (const auto &p : points)
      {
        cx += p[0];
        cy += p[1];
      }
    cx /= points.size();
    cy /= points.size();
    double scale = 0;
    for (const auto &p : points)
      scale = std::max(scale, std::hypot(p[0] - cx, p[1] - cy));
    if (scale == 0)
      return circle;

    dealii::FullMatrix<double> A(3, 3);
    dealii::Vector<double>     rhs(3), coef(3);
    for (const auto &p : points)
      {
        const double x = (p[0] - cx) / scale, y = (p[1] - cy) / scale;
        const double row[3] = {x, y, 1.0};
        const double b      = -(x * x + y * y);
        for (unsigned int i = 0; i < 3; ++i)
          {
            for (unsigned int j = 0; j < 3; ++j)
              A(i, j) += row[i] * row[j];
            rhs(i) += row[i] * b;
          }
      }
    // Collinear points: the fit degenerates to an infinite radius.
    dealii::FullMatrix<double> inverse(3, 3);
    const double               det  = A.determinant();
    const double               norm = A.frobenius_norm();
    if (std::abs(det) < 1e-12 * norm * norm * norm)
      return circle;
    inverse.invert(A);
    inverse.vmult(coef, rhs);
    const double xc = -0.5 * coef(0), yc = -0.5 * coef(1);
    const double r2 = xc * xc + yc * yc - coef(2);
    if (r2 <= 0 || std::sqrt(r2) > 1e8)
      return circle;
    circle.x      = cx + scale * xc;
    circle.y      = cy + scale * yc;
    circle.radius = scale * std::sqrt(r2);
    return circle;
  }

  double
  signed_meniscus_radius(const std::vector<std::array<double, 2>> &rz_points,
                         const double                              r_mid)
  {
    const FittedCircle c = fit_circle(rz_points);
    if (!std::isfinite(c.radius))
      return c.radius;
    return c.x < r_mid ? c.radius : -c.radius;
  }
} // namespace livebridge
