// Compiled by ctest, not linked (tests/CMakeLists.txt, fields.guard_*): the guard every settings
// table has (base/field_table.h, covers_every_field) on a struct of its own. As written it
// compiles; with -DOC_PROBE_NEW_FIELD the struct gains a field its table has no row for, and the
// guard must stop the build naming it.
#include "base/field_table.h"

namespace oc {

struct ProbeSettings {
  float opacity = 0.5f;
  uint32_t samples = 4;
#ifdef OC_PROBE_NEW_FIELD
  float roughness = 0.0f;  // added to the struct, not to the table
#endif
};

constexpr Field<ProbeSettings> kProbeFields[] = {
    Field<ProbeSettings>("opacity", &ProbeSettings::opacity, "how much light a leaf stops")
        .in(0, 1),
    Field<ProbeSettings>("samples", &ProbeSettings::samples, "samples a leaf").in(1, 64),
};

static_assert(covers_every_field(kProbeFields), "ProbeSettings: a field has no row");

}  // namespace oc
