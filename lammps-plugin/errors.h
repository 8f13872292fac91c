// Errors found on one rank only (a non-finite force, an atom through a wall). LAMMPS's error->one
// ends the run with MPI_Abort, which does not flush stdout when it is a pipe or a file: the message
// and the log lines before it would be lost. This flushes them, says the message on stderr
// (unbuffered), then calls error->one. [[noreturn]], as error->one is: a call in a particle loop
// then costs the loop nothing (no state kept alive across it).
#pragma once

#include "comm.h"
#include "error.h"
#include "lammps.h"

#include <cstdio>
#include <string>

namespace jkrflow {

template <typename... Args>
[[noreturn]] void error_one(LAMMPS_NS::LAMMPS *lmp, const std::string &file, int line, const std::string &format, Args &&...args)
{
  const std::string msg = fmt::format(format, std::forward<Args>(args)...);
  if (lmp->screen) fflush(lmp->screen);
  if (lmp->logfile) fflush(lmp->logfile);
  fprintf(stderr, "ERROR on proc %d: %s\n", lmp->comm->me, msg.c_str());
  fflush(stderr);
  lmp->error->one(file, line, msg);   // the [[noreturn]] overload (not the formatting template)
}

}  // namespace jkrflow
