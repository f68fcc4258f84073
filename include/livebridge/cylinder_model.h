#pragma once

#include <livebridge/biology.h>

#include <array>

namespace livebridge
{
  /**
   * The paper's cylinder model, eq. (2): the bridge is a cylinder of radius
   * R1 and height b; it gains alpha * 2 pi R1 b lambda per unit time by
   * growth in its rim and loses 2 * 2 pi R1 h v_s to the two films, so for
   * fixed plates
   *   R1(t) = k t + R1(0),  k = alpha lambda - 2 h v_s / b,
   *   R1(0) = sqrt(V0 / (pi b)).
   * With an early spreading phase v_s is piecewise constant and R1(t)
   * piecewise linear. Growth (Biology/Growth) and the films (Film/Active)
   * can be switched off: their term drops out of k.
   *
   * Plates that move apart at speed v (b(t) = b + v t) keep V = pi R1^2 b(t),
   * so d(R1 sqrt(b))/dt = sqrt(b) (alpha lambda - 2 h v_s / b), and
   *   R1 sqrt(b) = R1(0) sqrt(b0) + (2 alpha lambda / (3 v)) (b^3/2 - b0^3/2)
   *                - (4 h v_s / v) (b^1/2 - b0^1/2)
   * on each piece of constant v_s, evaluated in a form without the 1/v
   * cancellation. Everything here is closed form. Units: µm, h.
   */
  class CylinderModel
  {
  public:
    /**
     * @param separation_speed v [µm/h], >= 0 (Geometry/Plate separation speed)
     * @param films the films on both plates (Film/Active); growth is
     *        biology.growth
     */
    CylinderModel(const BiologyParameters &biology,
                  double                   plate_gap,
                  double                   initial_volume,
                  double                   separation_speed = 0.0,
                  bool                     films            = true);

    /** Thinning velocity k = dR1/dt at time t [µm/h]. */
    double
    k(double t) const;
    /** k at the initial gap for the late (constant) spreading velocity
     *  [µm/h]: the slope of R1(t) after the early phase for fixed plates. */
    double
    k_late() const;
    /** Plate gap b(t) = b + v t [µm]. */
    double
    plate_gap(double t) const;
    /** R1(0) = sqrt(V0/(pi b)) [µm]. */
    double
    initial_radius() const;
    /** R1(t) [µm], eq. (2). */
    double
    radius(double t) const;
    /** Bridge volume pi R1^2 b(t) [µm^3]. */
    double
    volume(double t) const;
    /** Volume grown up to t: int_0^t alpha 2 pi R1 b lambda dt [µm^3]. */
    double
    grown_volume(double t) const;
    /** Volume shed to both films up to t: int_0^t 4 pi R1 h v_s dt [µm^3]. */
    double
    film_volume(double t) const;
    /**
     * First time at which R1 reaches @p rupture_radius, or a negative value
     * if it never does.
     */
    double
    rupture_time(double rupture_radius) const;

    /** b_crit = 2 h v_s / (alpha lambda) for the late v_s [µm]. */
    static double
    critical_gap(const BiologyParameters &biology);
    /**
     * Smallest aggregate radius with k >= 0 at compression ratio C:
     * R0 = h v_s / (alpha lambda (1 - C)) [µm].
     */
    static double
    critical_aggregate_radius(const BiologyParameters &biology, double C);

  private:
    /** A stretch of time with constant v_s, from t0 with R1 = R and gap
     *  b, and the volumes grown and shed before it (moving plates). */
    struct Piece
    {
      double t0, R, b, v_s, grown, shed;
    };
    /** k at gap b for spreading velocity v_s, without the stretching
     *  term -R1 v/(2b) [µm/h]. */
    double
    rate(double v_s, double b) const;
    /** The piece that holds time t (moving plates). */
    const Piece &
    piece(double t) const;
    /** R1, int R1 dt and int R1 b dt over [t0, t0 + tau] on a piece. */
    std::array<double, 3>
    on_piece(const Piece &p, double tau) const;
    /** First tau on @p p, up to @p tau_end, with R1 <= rupture_radius, or
     *  a negative value. */
    double
    rupture_on_piece(const Piece &p,
                     double       tau_end,
                     double       rupture_radius) const;
    /** int_{t0}^{t1} R1 dt on a piece where R1 is linear (fixed plates). */
    double
    radius_integral(double t0, double t1) const;

    const BiologyParameters biology;
    const double            b;
    const double            V0;
    const double            v;
    const bool              films;
    /** Growth term alpha lambda, or 0 without growth [µm/h]. */
    const double g;
    /** Early and late piece (moving plates). */
    std::array<Piece, 2> pieces;
  };
} // namespace livebridge
