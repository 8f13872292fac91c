// lammpsplugin_init: registers every jkrflow style with the LAMMPS that loads jkrflow.so.
#include "lammpsplugin.h"
#include "version.h"

#include "compute_agglomerate.h"
#include "fix_cfd_couple.h"
#include "fix_fluid_force.h"
#ifdef JKRFLOW_HAVE_HDF5
#include "fix_jkrflow_hdf5.h"
#endif
#include "fix_wall_jkr.h"
#include "pair_jkr_rolling.h"

using namespace LAMMPS_NS;

static Pair *pair_jkr_rolling_creator(LAMMPS *lmp) { return new PairJKRRolling(lmp); }
static Fix *fix_fluid_force_creator(LAMMPS *lmp, int argc, char **argv) { return new FixFluidForce(lmp, argc, argv); }
static Compute *compute_agglomerate_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputeAgglomerate(lmp, argc, argv);
}
#ifdef JKRFLOW_HAVE_HDF5
static Fix *fix_hdf5_creator(LAMMPS *lmp, int argc, char **argv) { return new FixJkrflowHDF5(lmp, argc, argv); }
#endif
static Fix *fix_cfd_couple_creator(LAMMPS *lmp, int argc, char **argv) { return new FixCfdCouple(lmp, argc, argv); }
static Fix *fix_wall_jkr_creator(LAMMPS *lmp, int argc, char **argv) { return new FixWallJKR(lmp, argc, argv); }

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.handle = handle;
  plugin.author = "jkrflow developers";

  plugin.style = "pair";
  plugin.name = "jkr/rolling";
  plugin.info = "jkrflow " JKRFLOW_VERSION ": JKR adhesive contact with hysteresis, damping, friction, rolling resistance";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &pair_jkr_rolling_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "wall/jkr";
  plugin.info = "jkrflow " JKRFLOW_VERSION ": the jkr/rolling contact against plane and cylinder walls";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_wall_jkr_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "fluid/force";
  plugin.info = "jkrflow " JKRFLOW_VERSION ": drag, lift and fluid torque from a prescribed field or the CFD coupler";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_fluid_force_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "cfd/couple";
  plugin.info = "jkrflow " JKRFLOW_VERSION ": two-way coupling with a spawned CFD solver (lesDemFoam)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_cfd_couple_creator;
  (*register_plugin)(&plugin, lmp);

#ifdef JKRFLOW_HAVE_HDF5
  plugin.name = "jkrflow/hdf5";
  plugin.info = "jkrflow " JKRFLOW_VERSION ": run output in one parallel HDF5 file (statistics, snapshots, parameters) + XDMF";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_hdf5_creator;
  (*register_plugin)(&plugin, lmp);
#endif

  plugin.style = "compute";
  plugin.name = "agglomerate";
  plugin.info = "jkrflow " JKRFLOW_VERSION ": agglomerates from the contact graph, deposition, radial C_r/C";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &compute_agglomerate_creator;
  (*register_plugin)(&plugin, lmp);
}
