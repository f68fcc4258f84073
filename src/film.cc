#include <deal.II/base/numbers.h>

#include <livebridge/film.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace livebridge
{
  using dealii::numbers::PI;

  void
  FilmParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Film");
    prm.add_parameter("Diffusivity",
                      diffusivity,
                      "[µm^2/h] Regularising diffusivity D_f of the film "
                      "density. The characteristic scheme needs none (0); a "
                      "pulled logistic front runs at v_s + 2 sqrt(D_f alpha), "
                      "so keep D_f alpha << v_s^2.",
                      Patterns::Double(0.0, 1.0e4));
    prm.add_parameter("Mesh spacing",
                      mesh_spacing,
                      "[µm] Node spacing dr of the radial film mesh (the "
                      "film step is dr / v_s) and cell size dx of the planar "
                      "film grid of 3D scenes (step dx / (2 v_s)).",
                      Patterns::Double(0.01, 100.0));
    prm.add_parameter(
      "Receding foot",
      receding_foot,
      "What a foot that recedes (the bridge thins) leaves on the plate: "
      "'leaves film' (the cells of the old foot stay on the fibronectin as "
      "film of density 1, taken from the bridge: the film then takes "
      "2 pi r_c h (v_s - dr_c/dt) from the bridge, the kinematic flux "
      "through the moving root) or 'retracts' (they retract into the bridge: "
      "the film takes exactly 2 pi r_c h v_s, the cylinder model's loss term, "
      "and the freed plate area starts bare). Phase-field level only: the "
      "reduced levels always take 2 pi r_c h v_s per plate, as 'retracts'.",
      Patterns::Selection("leaves film|retracts"));
    prm.add_parameter(
      "Plate film",
      plate_film,
      "Film model of 3D scenes: 'planar' (the 2-D film density rho(x, y) on "
      "a Cartesian grid of cell size Mesh spacing covering each plate, "
      "rooted along the edge of a foot of any shape, which is the trace "
      "phi > 1/2 of the bridge on the plate; docs/model.md §3.3) or "
      "'radial' (the 1-D radial film about the z axis rooted at the "
      "contact radius: a round foot centred on the axis). Axisymmetric and "
      "2-D Cartesian scenes always use the radial film.",
      Patterns::Selection("planar|radial"));
    prm.add_parameter("Active",
                      active,
                      "A spreading film on every plate that carries a bridge "
                      "foot, fed from the foot's edge, at every level (false: "
                      "no film and no loss to it, for closed capillary "
                      "scenes; the cylinder model's k is then alpha lambda).",
                      Patterns::Bool());
    prm.leave_subsection();
  }

  RadialFilm::RadialFilm(const BiologyParameters &biology,
                         const FilmParameters    &parameters,
                         const double             r_root,
                         const double             r_max)
      : biology(biology)
      , parameters(parameters)
      , dr(parameters.mesh_spacing)
  {
    if (!(r_root >= 0) || !(r_max > r_root + 2 * dr))
      throw std::invalid_argument("RadialFilm: need 0 <= r_root < r_max");
    const unsigned int n = std::ceil(r_max / dr) + 1;
    for (unsigned int i = 0; i < n; ++i)
      r.push_back(i * dr);
    rho.assign(n, 0.0);
    root_node = 0;
    set_root(r_root);
    inflow  = 0; // the initial foot is not film
    initial = volume();
  }

  double
  RadialFilm::volume() const
  {
    // Nodal (lumped) quadrature, consistent with the shift below.
    double v = 0;
    for (unsigned int i = root_node + 1; i < r.size(); ++i)
      v += rho[i] * r[i];
    return biology.film_thickness * 2 * PI * dr * v;
  }

  void
  RadialFilm::set_root(const double r_root)
  {
    const unsigned int node =
      std::min<unsigned int>(std::floor(r_root / dr + 1e-12), r.size() - 3);
    const double w = biology.film_thickness * 2 * PI * dr;
    // Nodes leaving the film under an advancing foot give their volume to
    // the bridge (negative inflow); nodes freed by a receding foot are film
    // at full density taken from the bridge.
    for (unsigned int i = root_node + 1; i <= node; ++i)
      inflow -= w * rho[i] * r[i];
    const bool retract = parameters.receding_foot == "retracts";
    for (unsigned int i = node + 1; i <= root_node; ++i)
      inflow += retract ? 0.0 : w * r[i];
    for (unsigned int i = 0; i <= node; ++i)
      rho[i] = 1.0;
    for (unsigned int i = node + 1; i <= root_node; ++i)
      rho[i] = retract ? 0.0 : 1.0;
    root_node = node;
  }

  void
  RadialFilm::detach()
  {
    // nodes 0..root_node were foot, not film: emptying them changes neither
    // the film volume nor the books; with root_node = 0 the root flux is
    // 2 pi r_0 h v_s = 0
    for (unsigned int i = 0; i <= root_node; ++i)
      rho[i] = 0.0;
    root_node = 0;
  }

  void
  RadialFilm::step(const double dt)
  {
    const double       w     = biology.film_thickness * 2 * PI * dr;
    const double       alpha = biology.growth_rate();
    const unsigned int n     = r.size();
    // 1. Shift along characteristics (r -> r + dr), conserving r rho. The
    //    last node is an outflow boundary; the mesh is sized so the front
    //    never reaches it.
    if (rho[n - 2] > 1e-12)
      throw std::runtime_error("RadialFilm: the film reached the end of its "
                               "mesh");
    for (unsigned int i = n - 1; i > root_node; --i)
      rho[i] = rho[i - 1] * r[i - 1] / r[i];
    // The node shifted out of the foot carried r_root rho = r_root: the
    // flux 2 pi r_root h v_s dt.
    inflow += w * r[root_node];
    // 2. Logistic growth, exact: rho e^{a dt} / (1 - rho + rho e^{a dt}).
    const double e = std::exp(alpha * dt);
    for (unsigned int i = root_node + 1; i < n; ++i)
      {
        const double old = rho[i];
        rho[i]           = old * e / (1.0 - old + old * e);
        growth += w * (rho[i] - old) * r[i];
      }
    // 3. Implicit conservative diffusion, rho = 1 at the root node and no
    //    flux at the far end: (I - dt D L) rho_new = rho, a tridiagonal
    //    system solved by the Thomas algorithm. The r-weighted fluxes
    //    telescope, so all volume it adds came through the root face.
    if (parameters.diffusivity > 0)
      {
        const unsigned int  first = root_node + 1, m = n - first;
        const double        c = dt * parameters.diffusivity / (dr * dr);
        std::vector<double> lower(m), diag(m), upper(m), rhs(m);
        for (unsigned int k = 0; k < m; ++k)
          {
            const unsigned int i  = first + k;
            const double       rm = r[i] - 0.5 * dr;
            const double       rp = (i + 1 < n) ? r[i] + 0.5 * dr : 0.0;
            lower[k]              = -c * rm / r[i];
            upper[k]              = -c * rp / r[i];
            diag[k]               = 1.0 + c * (rm + rp) / r[i];
            rhs[k]                = rho[i] - (k == 0 ? lower[k] * 1.0 : 0.0);
          }
        for (unsigned int k = 1; k < m; ++k)
          {
            const double f = lower[k] / diag[k - 1];
            diag[k] -= f * upper[k - 1];
            rhs[k] -= f * rhs[k - 1];
          }
        double change = 0;
        for (unsigned int k = m; k-- > 0;)
          {
            const unsigned int i   = first + k;
            const double       old = rho[i];
            rho[i] =
              (rhs[k] - (k + 1 < m ? upper[k] * rho[i + 1] : 0.0)) / diag[k];
            change += (rho[i] - old) * r[i];
          }
        inflow += w * change;
      }
    t_film += dt;
    ++n_steps;
  }

  void
  RadialFilm::advance_to(const double t, const double r_root)
  {
    set_root(r_root);
    for (;;)
      {
        const double v_s = biology.spreading_velocity_at(t_film);
        if (v_s <= 0)
          {
            t_film = std::max(t_film, t);
            return;
          }
        const double dt = dr / v_s;
        if (t_film + dt > t * (1 + 1e-12))
          return;
        step(dt);
      }
  }

  double
  RadialFilm::front_radius() const
  {
    // The leading edge: outermost crossing of the edge density.
    const double edge = edge_density;
    for (unsigned int i = r.size() - 1; i > root_node; --i)
      if (rho[i - 1] >= edge && rho[i] < edge)
        return r[i - 1] + (rho[i - 1] - edge) / (rho[i - 1] - rho[i]) * dr;
    return r[root_node];
  }

  double
  RadialFilm::half_density_radius() const
  {
    for (unsigned int i = r.size() - 1; i > root_node; --i)
      if (rho[i - 1] >= 0.5 && rho[i] < 0.5)
        return r[i - 1] + (rho[i - 1] - 0.5) / (rho[i - 1] - rho[i]) * dr;
    return r[root_node];
  }

} // namespace livebridge
