#pragma once

#include <cstdint>
#include <vector>

#include "ice_ridge_dem/engine/punch.h"

namespace ice_ridge_dem
{
/// The keel against a structure (issue 15): the punch's keel (same generator, bonds and layer) in
/// a rectangular domain, and a rigid vertical cylinder through the layer and the keel driven
/// horizontally along +x. The structure moves and the keel's far field stays at rest: in the
/// frame of the ice this is a ridge drifting against a fixed structure, and the domain's walls
/// stay where they are while the structure travels away from the upstream wall and towards a
/// downstream wall placed far enough ahead for the keel's passive failure (docs/structure.md).
struct StructureSpec
{
  /// Material, water, keel and layer geometry, packing, bonds and step settings, as the punch
  /// reads them; keel.geometry.domain_box is the domain (it must be set). The indenter fields,
  /// bond_to_indenter, indenter_velocity_mps and final_displacement_m, are not used here.
  PunchSpec keel;
  double diameter_m = 3.0;         ///< of the structure
  double velocity_mps = 0.03;      ///< along +x, displacement-driven
  double travel_m = 2.0;           ///< the run ends when the structure has moved this far
  double start_x_m = -4.0;         ///< x of the structure's axis at the start (the domain is centred on 0)
  double steady_from_m = 1.0;      ///< the steady part: displacements from here to the end
  bool bond_to_structure = false;  ///< freeze bonds to the structure (a drifting keel meets it unfrozen)
};

/// z of the structure's bottom: below the deepest block a keel of the spec can have (twice its
/// thickness below the layer, the bound a loaded keel is checked against, and a block more).
double structureBottomZM(const StructureSpec& spec);

/// The keel's blocks the structure leaves in place at its start: those that overlap the
/// structure's footprint there (centre closer to its axis than its radius plus their own) are
/// removed, as if the structure had been set through the keel before the bonds froze.
std::vector<ParticleSpec> blocksClearOfStructure(const StructureSpec& spec, const std::vector<ParticleSpec>& blocks);
/// The same for slab blocks: a slab any of whose members overlaps the footprint is removed.
std::vector<ClumpSpec> slabsClearOfStructure(const StructureSpec& spec, const std::vector<ClumpSpec>& slabs);

/// The structure run: the world with the layer (a plane at its underside, fixed), the domain's
/// four side planes and the structure (a solid vertical cylinder from below the keel to the
/// layer's top, passing through the layer, which walls do not touch), the keel's blocks clear of
/// the structure, bonds formed. Its driven body is the structure, travelling along +x by
/// spec.keel.drive (the schedule of structure.velocity_mps to structure.travel_m by default); its
/// samples' force is the horizontal load against the travel (-F_x: the keel's load in the ice's
/// drift direction), their load_n's y and z the lateral and vertical (up positive) loads, and
/// its steady mean runs from structure.steady_from_m. Throws std::invalid_argument when
/// keel.geometry.domain_box is not set.
DrivenRun makeStructureRun(const StructureSpec& spec, const Keel& keel);
}  // namespace ice_ridge_dem
