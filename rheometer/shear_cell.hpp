#pragma once
// The plane-shear cell of Fig. 1(b) of the seed paper (SPEC §3): periodic in x (flow) and y
// (vorticity), a layer of free grains between two rough plates. Each plate is a slab of a
// random dense packing whose grains are frozen into one rigid body: the bottom plate is
// fixed, the top plate moves at V_top in x (and, under imposed pressure, freely in z).
#include <array>
#include <cstdint>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "rheometer/scene.hpp"

namespace granrheo::rheometer {

enum class Body : std::uint8_t { free = 0, bottom_plate = 1, top_plate = 2 };

/// Where everything is. Grain ids are assigned by body: [0, bottom_count) bottom plate,
/// [bottom_count, bottom_count + top_count) top plate, the rest free, so the body of a grain
/// survives any re-sorting of the arrays.
struct ShearCell {
  core::Box box;                ///< periodic x, y; z open, with room above the top plate
  double diameter = 0.0;        ///< [m] d
  double area = 0.0;            ///< [m^2] Lx Ly
  double bottom_plane = 0.0;    ///< [m] inner plane of the bottom plate (grain centres below it belong to it)
  double top_plane = 0.0;       ///< [m] inner plane of the top plate at the start
  double plate_thickness = 0.0; ///< [m]
  std::uint32_t bottom_count = 0, top_count = 0, free_count = 0;
  double bottom_mass = 0.0, top_mass = 0.0;  ///< [kg] sums of the plates' grain masses (lattice included)
  double free_solid_volume = 0.0;            ///< [m^3] sum of the free grains' volumes
  /// Lees-Edwards cell: no plates, periodic along z too, the layer is [0, h].
  bool lees_edwards = false;

  Body body_of(std::uint32_t id) const {
    if (id < bottom_count) return Body::bottom_plate;
    if (id < bottom_count + top_count) return Body::top_plate;
    return Body::free;
  }
  /// [m] gap between the inner planes when the top plate's inner plane is at z_top.
  double gap(double z_top) const { return z_top - bottom_plane; }
  /// [-] global volume fraction N Vp / (Lx Ly h) of the free grains (SPEC §4).
  double global_volume_fraction(double z_top) const { return free_solid_volume / (area * gap(z_top)); }
};

/// Saves or loads the cell's geometry (Archive: rheometer/checkpoint_archive.hpp).
template <class Archive>
void serialize(Archive& ar, ShearCell& c) {
  core::Vec3 lo = c.box.lo(), hi = c.box.hi();
  std::array<bool, 3> periodic{c.box.periodic(0), c.box.periodic(1), c.box.periodic(2)};
  ar("box_lo", lo);
  ar("box_hi", hi);
  ar("box_periodic", periodic);
  if constexpr (Archive::loading) c.box = core::Box(lo, hi, periodic);
  // Lees-Edwards images of a soft-engine box, as they were when saved.
  bool sheared = c.box.sheared();
  double offset = c.box.shear_offset(), velocity = c.box.shear_velocity();
  ar("box_sheared", sheared);
  if (sheared) {
    ar("box_shear_offset", offset);
    ar("box_shear_velocity", velocity);
    if constexpr (Archive::loading) c.box.set_lees_edwards(velocity, offset);
  }
  ar("diameter", c.diameter);
  ar("area", c.area);
  ar("bottom_plane", c.bottom_plane);
  ar("top_plane", c.top_plane);
  ar("plate_thickness", c.plate_thickness);
  ar("bottom_count", c.bottom_count);
  ar("top_count", c.top_count);
  ar("free_count", c.free_count);
  ar("bottom_mass", c.bottom_mass);
  ar("top_mass", c.top_mass);
  ar("free_solid_volume", c.free_solid_volume);
  ar("lees_edwards", c.lees_edwards);
}

/// Fills `p` (which must be empty) with the cell of `scene`: a random packing of the whole
/// slab (plates + layer) at the scene's volume fraction (cell.packing_fraction under imposed
/// pressure, drive.volume_fraction under imposed volume), cut into plates and layer; with
/// cell.boundary = "lees_edwards" a packing of the periodic box, all free. All grains start
/// at rest.
ShearCell build_shear_cell(core::Particles& p, const Scene& scene);

}  // namespace granrheo::rheometer
