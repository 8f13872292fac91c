// lammpsplugin_init: registers every jkrflow style with the LAMMPS that loads jkrflow.so.
#include "lammpsplugin.h"
#include "version.h"

#include "pair_jkr_rolling.h"

using namespace LAMMPS_NS;

static Pair *pair_jkr_rolling_creator(LAMMPS *lmp) { return new PairJKRRolling(lmp); }

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.handle = handle;
  plugin.author = "jkrflow developers";

  plugin.style = "pair";
  plugin.name = "jkr/rolling";
  plugin.info = "jkrflow " JKRFLOW_VERSION ": JKR adhesive contact with hysteresis and damping";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &pair_jkr_rolling_creator;
  (*register_plugin)(&plugin, lmp);
}
