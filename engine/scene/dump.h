// A stable, readable text form of the scene database and of flattened render jobs, used by
// `mirage --dump` and by the golden tests. Numbers print in their shortest exact form; order
// follows the file (elements by tag, declarations by first appearance).
#pragma once
#include <iosfwd>

#include "engine/scene/database.h"
#include "engine/scene/flatten.h"

namespace mirage {

void dump_database(const Database& db, std::ostream& os);
void dump_flat_scene(const RenderJob& job, const FlatScene& scene, std::ostream& os);

}  // namespace mirage
