#pragma once

#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>

#include <livebridge/checkpoint.h>

#include <livebridge/phase_field/cahn_hilliard.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace livebridge
{
  /**
   * The explicit transport of one phase-field step t -> t + dt that the
   * coupling terms build together: sources and velocities at the points of
   * CahnHilliard::cell_quadrature() of every locally owned cell, and the ALE
   * factor of moving plates.
   */
  template <int dim>
  struct StepContext
  {
    double                      t = 0, dt = 0;
    std::size_t                 n_points = 0;
    phase_field::Transport<dim> transport;
    /** Prepared for the fields of an output only: no step follows (it is
     *  rejected), and the terms keep what add_output() shows. */
    bool for_output = false;

    /** The source Gamma - s_film [1/h], zero until a term adds to it. */
    std::vector<double> &
    source()
    {
      if (transport.source.empty())
        transport.source.assign(n_points, 0.0);
      return transport.source;
    }
    /** The advecting velocity [µm/h], zero until a term sets it. */
    std::vector<dealii::Tensor<1, dim>> &
    velocity()
    {
      if (transport.velocity.empty())
        transport.velocity.assign(n_points, dealii::Tensor<1, dim>());
      return transport.velocity;
    }
  };

  /**
   * The mean over each locally owned cell of a field given at the points of
   * CahnHilliard::cell_quadrature() (the layout of StepContext::source): the
   * cell data by which a term shows a quadrature-point field in the output.
   */
  template <int dim>
  dealii::Vector<float>
  cell_means(const phase_field::CahnHilliard<dim> &ch,
             const std::vector<double>            &at_points)
  {
    const unsigned int    nq = ch.cell_quadrature().size();
    dealii::Vector<float> means(ch.get_triangulation().n_active_cells());
    for (const auto &cell : ch.get_dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const std::size_t first = cell->active_cell_index() * nq;
          double            sum   = 0;
          for (unsigned int k = 0; k < nq; ++k)
            sum += at_points[first + k];
          means(cell->active_cell_index()) = sum / nq;
        }
    return means;
  }

  /** What the coupling terms book for the outputs and the tissue budget. */
  struct CouplingBooks
  {
    /** Volume grown in the bulk and in the films so far [µm^3]. */
    double grown_volume = 0;
    /** h int rho over both plates [µm^3]. */
    double film_volume = 0;
    /** Leading edge of the film on the bottom (0) and top (1) plate [µm]. */
    std::array<std::optional<double>, 2> film_front;
  };

  /**
   * One piece of the living bridge's physics coupled to the Cahn-Hilliard
   * core by operator splitting: before each phase-field step it adds its
   * explicit part of the transport (prepare, then finish once every term
   * has prepared), and it keeps or undoes its own state when the step is
   * accepted or rejected. A term owns its parameters (read from the scene
   * when it is made) and its fields; it sets them up again after the mesh
   * changed. A new term is one class derived from this one plus a line in
   * LivingBridge's constructor.
   */
  template <int dim>
  class CouplingTerm
  {
  public:
    virtual ~CouplingTerm() = default;

    /** A short name (for logs and docs). */
    virtual std::string
    name() const = 0;
    /** Add this term's part of the step (phi^n is the current state). */
    virtual void
    prepare(StepContext<dim> &step) = 0;
    /** After every term prepared (e.g. the mesh velocity on top of u). */
    virtual void
    finish(StepContext<dim> &)
    {
    }
    /** The step was accepted. */
    virtual void
    accept()
    {
    }
    /** The step was rejected: back to the state before prepare(). */
    virtual void
    reject()
    {
    }
    /** The mesh changed (refinement, coarsening): set up fields again. */
    virtual void
    mesh_changed()
    {
    }
    /** Add this term's volumes and fronts. */
    virtual void
    add_books(CouplingBooks &) const
    {
    }
    /** Add this term's fields to the solution files of an output (the
     *  vectors must stay valid until the patches are built). @p step is a
     *  step from the output's state, prepared by every term with
     *  StepContext::for_output set, so a field of the step (a source, a
     *  velocity) is the one the next step would use on the current mesh. */
    virtual void
    add_output(dealii::DataOut<dim> &, const StepContext<dim> &)
    {
    }
    /** One file of a term's own output series (a field that does not live
     *  on the bulk mesh): the series (e.g. "film_bottom" for
     *  film_bottom.pvd) and the file name in the output directory. */
    struct SeriesFile
    {
      std::string series, file;
    };
    /** Write this term's own output files of output number @p counter at
     *  time @p t into @p directory (rank 0 writes, every rank returns the
     *  same list). */
    virtual std::vector<SeriesFile>
    write_series(const std::string & /*directory*/,
                 unsigned int /*counter*/,
                 double /*t*/) const
    {
      return {};
    }
    /** Drop what the term's solvers keep from earlier solves
     *  (preconditioners built on earlier matrices). Called where a
     *  checkpoint is written, so that the run going on and a run resumed
     *  from the checkpoint take the same path. */
    virtual void
    forget_solver_state()
    {
    }
    /** Write the state a resumed run needs (between steps) into a
     *  checkpoint; a term whose fields follow from phi^n keeps nothing. */
    virtual void
    save(CheckpointOut &) const
    {
    }
    /** Read what save() wrote. */
    virtual void
    load(CheckpointIn &)
    {
    }
  };
} // namespace livebridge
