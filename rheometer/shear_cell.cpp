#include "rheometer/shear_cell.hpp"

#include <cmath>
#include <numbers>

#include "core/errors.hpp"
#include "core/packing.hpp"

namespace granrheo::rheometer {

ShearCell build_shear_cell(core::Particles& p, const Scene& scene) {
  require(p.size() == 0, "shear cell particles", p.size(), "an empty set");
  const double d = scene.grains.diameter;
  const CellSpec& c = scene.cell;
  ShearCell cell;
  cell.diameter = d;
  cell.plate_thickness = c.plate_thickness_d * d;
  const double lx = c.lx_d * d, ly = c.ly_d * d, h = c.height_d * d;
  const double slab = h + 2.0 * cell.plate_thickness;
  cell.area = lx * ly;
  cell.bottom_plane = cell.plate_thickness;
  cell.top_plane = cell.plate_thickness + h;

  const double phi = scene.drive.mode == DriveMode::volume ? scene.drive.volume_fraction
                                                           : c.packing_fraction;
  // Mean grain volume of diameters uniform in d (1 +- w): pi d^3 (1 + w^2) / 6.
  const double w = scene.grains.polydispersity;
  const double mean_volume = std::numbers::pi / 6.0 * d * d * d * (1.0 + w * w);
  core::Particles packed;
  const bool le = c.lees_edwards;
  const double packed_height = le ? h : slab;
  const core::Box packing_box({0.0, 0.0, 0.0}, {lx, ly, packed_height}, {true, true, le});
  core::PackingOptions opt;
  opt.count = static_cast<std::size_t>(std::llround(phi * lx * ly * packed_height / mean_volume));
  opt.diameter = d;
  opt.polydispersity = w;
  opt.density = scene.grains.density;
  opt.seed = scene.seed;
  // Hard spheres must start apart: an overlap left by the packing would make the rigid
  // engine collide the pair again and again at the same instant.
  if (scene.engine.kind != EngineKind::soft) opt.overlap_tolerance = 1e-8;
  if (c.packing_overlap_d > 0.0) opt.overlap_tolerance = c.packing_overlap_d;
  core::add_random_packing(packed, packing_box, opt);
  if (le) {  // wall-free: every grain free, the layer is the periodic box [0, h]
    cell.lees_edwards = true;
    cell.plate_thickness = 0.0;
    cell.bottom_plane = 0.0;
    cell.top_plane = h;
    for (std::size_t i = 0; i < packed.size(); ++i) {
      p.add(packed.position[i], packed.radius[i], scene.grains.density);
      ++cell.free_count;
      cell.free_solid_volume += 4.0 / 3.0 * std::numbers::pi * std::pow(packed.radius[i], 3);
    }
    cell.box = packing_box;
    return cell;
  }

  // Ids by body: bottom plate, top plate, free layer.
  auto body = [&](std::size_t i) {
    const double z = packed.position[i].z;
    return z < cell.bottom_plane ? Body::bottom_plate
                                 : (z > cell.top_plane ? Body::top_plate : Body::free);
  };
  // Behind each plate (on its outer face) a square lattice of touching grains, frozen into
  // the plate: a random slab 1-1.5 d thick has holes a grain can squeeze through, the
  // lattice's holes are 0.41 d wide. The layer does not reach it, so the roughness it feels
  // is the random packing's.
  auto freeze_into = [&](std::size_t k, Body b) {
    (b == Body::bottom_plate ? cell.bottom_count : cell.top_count) += 1;
    (b == Body::bottom_plate ? cell.bottom_mass : cell.top_mass) += p.mass[k];
    p.freeze(k);
  };
  const int nx = std::max(1, static_cast<int>(std::floor(lx / d)));
  const int ny = std::max(1, static_cast<int>(std::floor(ly / d)));
  auto add_backing = [&](double z, Body b) {
    for (int a = 0; a < nx; ++a)
      for (int q = 0; q < ny; ++q)
        freeze_into(p.add({(a + 0.5) * lx / nx, (q + 0.5) * ly / ny, z}, 0.5 * d, scene.grains.density), b);
  };
  for (Body wanted : {Body::bottom_plate, Body::top_plate, Body::free}) {
    if (wanted == Body::bottom_plate) add_backing(0.5 * d, wanted);
    if (wanted == Body::top_plate) add_backing(slab - 0.5 * d, wanted);
    for (std::size_t i = 0; i < packed.size(); ++i) {
      if (body(i) != wanted) continue;
      const std::size_t k = p.add(packed.position[i], packed.radius[i], scene.grains.density);
      const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(packed.radius[i], 3);
      if (wanted == Body::free) {
        ++cell.free_count;
        cell.free_solid_volume += volume;
      } else {
        freeze_into(k, wanted);
      }
    }
  }
  require(cell.bottom_count > 0 && cell.top_count > 0, "cell.plate_thickness_d", c.plate_thickness_d,
          "thick enough to hold grains");
  // Room above the top plate for dilation (a layer may expand by half its height).
  const double top = slab + 0.5 * h + d;
  cell.box = core::Box({0.0, 0.0, -d}, {lx, ly, top}, {true, true, false});
  return cell;
}

}  // namespace granrheo::rheometer
