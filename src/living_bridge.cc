/**
 * The living bridge: the coupling terms of a scene around the phase-field
 * core.
 */
#include <livebridge/darcy.h>
#include <livebridge/film_sink.h>
#include <livebridge/living_bridge.h>
#include <livebridge/nutrient.h>
#include <livebridge/plate_motion.h>
#include <livebridge/serialization.h>

namespace livebridge
{
  template <int dim>
  LivingBridge<dim>::LivingBridge(const SceneParameters          &p,
                                  phase_field::CahnHilliard<dim> &ch,
                                  const double                    initial_gap)
      : ch(ch)
      , initial_gap(initial_gap)
  {
    const double speed = p.geometry.plate_separation_speed;
    if (speed > 0)
      {
        auto motion =
          std::make_unique<PlateMotion<dim>>(speed, initial_gap, ch);
        plates = motion.get();
        terms.push_back(std::move(motion));
      }
    if (p.biology.growth)
      terms.push_back(std::make_unique<NutrientGrowth<dim>>(p, ch));
    if (p.film.active)
      terms.push_back(std::make_unique<FilmSink<dim>>(p, ch));
    if (p.model.flow == "darcy" &&
        (p.biology.growth || p.film.active || p.flow.korteweg || speed > 0))
      terms.push_back(std::make_unique<DarcyFlow<dim>>(p, ch));
    mesh_connection =
      const_cast<dealii::parallel::distributed::Triangulation<dim> &>(
        ch.get_triangulation())
        .signals.any_change.connect([this]() {
          for (auto &term : terms)
            term->mesh_changed();
        });
  }

  template <int dim>
  LivingBridge<dim>::~LivingBridge() = default;

  template <int dim>
  void
  LivingBridge<dim>::prepare_step(const double t, const double dt)
  {
    StepContext<dim> step;
    step.t        = t;
    step.dt       = dt;
    step.n_points = std::size_t(ch.get_triangulation().n_active_cells()) *
                    ch.cell_quadrature().size();
    for (auto &term : terms)
      term->prepare(step);
    for (auto &term : terms)
      term->finish(step);
    ch.set_transport(std::move(step.transport));
  }

  template <int dim>
  void
  LivingBridge<dim>::accept_step()
  {
    for (auto &term : terms)
      term->accept();
  }

  template <int dim>
  void
  LivingBridge<dim>::reject_step()
  {
    for (auto &term : terms)
      term->reject();
  }

  template <int dim>
  double
  LivingBridge<dim>::gap() const
  {
    return plates ? plates->gap() : initial_gap;
  }

  template <int dim>
  void
  LivingBridge<dim>::add_output(dealii::DataOut<dim> &data_out,
                                const double          t,
                                const double          dt)
  {
    output_step            = StepContext<dim>();
    output_step.t          = t;
    output_step.dt         = dt;
    output_step.for_output = true;
    output_step.n_points =
      std::size_t(ch.get_triangulation().n_active_cells()) *
      ch.cell_quadrature().size();
    for (auto &term : terms)
      term->prepare(output_step);
    for (auto &term : terms)
      term->finish(output_step);
    for (auto &term : terms)
      term->add_output(data_out, output_step);
    for (auto &term : terms)
      term->reject();
  }

  template <int dim>
  void
  LivingBridge<dim>::forget_solver_state()
  {
    for (auto &term : terms)
      term->forget_solver_state();
  }

  template <int dim>
  std::vector<typename CouplingTerm<dim>::SeriesFile>
  LivingBridge<dim>::write_series(const std::string &directory,
                                  const unsigned int counter,
                                  const double       t) const
  {
    std::vector<typename CouplingTerm<dim>::SeriesFile> files;
    for (const auto &term : terms)
      for (auto &f : term->write_series(directory, counter, t))
        files.push_back(std::move(f));
    return files;
  }

  template <int dim>
  void
  LivingBridge<dim>::save(CheckpointOut &ar) const
  {
    std::vector<std::string> names;
    for (const auto &term : terms)
      names.push_back(term->name());
    ar << names;
    for (const auto &term : terms)
      term->save(ar);
  }

  template <int dim>
  void
  LivingBridge<dim>::load(CheckpointIn &ar)
  {
    std::vector<std::string> names, here;
    ar >> names;
    for (const auto &term : terms)
      here.push_back(term->name());
    if (names != here)
      throw std::runtime_error(
        "the checkpoint holds other coupling terms than this scene");
    for (auto &term : terms)
      term->load(ar);
  }

  template <int dim>
  CouplingBooks
  LivingBridge<dim>::books() const
  {
    CouplingBooks b;
    for (const auto &term : terms)
      term->add_books(b);
    return b;
  }

  template class LivingBridge<2>;
  template class LivingBridge<3>;
} // namespace livebridge
