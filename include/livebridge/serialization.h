#pragma once

/**
 * Boost serialization of the project's plain types for checkpoints
 * (include only where a checkpoint is written or read).
 */
#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/array.hpp>
#include <boost/serialization/map.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

#include <livebridge/checkpoint.h>
#include <livebridge/output.h>

#include <optional>

namespace boost
{
  namespace serialization
  {
    /** std::optional<T> as a flag and, if set, the value. */
    template <class Archive, class T>
    void
    serialize(Archive &ar, std::optional<T> &value, const unsigned int)
    {
      bool has = value.has_value();
      ar  &has;
      if (Archive::is_loading::value)
        {
          if (has)
            {
              T   v{};
              ar &v;
              value = v;
            }
          else
            value.reset();
        }
      else if (has)
        ar &*value;
    }
  } // namespace serialization
} // namespace boost

namespace livebridge
{
  template <class Archive>
  void
  serialize(Archive &ar, ObservableRecord &r, const unsigned int)
  {
    ar &r.t_h &r.R1_um &r.R_neck_um &r.R2_um &r.r_contact_top_um &r
      .r_contact_bottom_um &r.R_film_top_um &r.R_film_bottom_um &r
      .V_bridge_um3 &r.V_film_um3 &r.energy &r.dt_h &r.n_cells &r.n_dofs &r
      .wall_s &r.V_tissue_um3;
  }
} // namespace livebridge
