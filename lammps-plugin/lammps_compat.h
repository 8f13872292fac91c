// Guards for the LAMMPS API changes between the 2021 stable release (Debian 12) and current
// LAMMPS. JKRFLOW_LAMMPS_VERSION (e.g. 20210929) is derived from version.h by CMake.
#pragma once

#ifndef JKRFLOW_LAMMPS_VERSION
#error "JKRFLOW_LAMMPS_VERSION must be defined (CMake derives it from LAMMPS's version.h)"
#endif

#include "neighbor.h"
#if JKRFLOW_LAMMPS_VERSION < 20220324
#include "neigh_request.h"
#endif

namespace jkrflow {

// A half neighbor list with contact history, cut off by the pair cutoff (not by r_i + r_j + skin,
// which would drop JKR contacts stretched in tension beyond the skin).
template <class Requestor>
inline void request_history_list(LAMMPS_NS::Neighbor *neighbor, Requestor *self, int instance)
{
#if JKRFLOW_LAMMPS_VERSION < 20220324
  int irequest = neighbor->request(self, instance);
  neighbor->requests[irequest]->history = 1;
#else
  (void) instance;
  neighbor->add_request(self, LAMMPS_NS::NeighConst::REQ_HISTORY);
#endif
}

}  // namespace jkrflow

// Pair::transfer_history gained two type arguments with the 2023 granular refactor (8Feb2023).
#if JKRFLOW_LAMMPS_VERSION < 20230208
#define JKRFLOW_TRANSFER_HISTORY_ARGS double *source, double *target
#else
#define JKRFLOW_TRANSFER_HISTORY_ARGS double *source, double *target, int, int
#endif

// Comm's per-style entry points were merged into overloads of forward_comm/reverse_comm in 2022.
#include "comm.h"
#include "compute.h"
namespace jkrflow {
inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Compute *c)
{
#if JKRFLOW_LAMMPS_VERSION < 20220324
  comm->forward_comm_compute(c);
#else
  comm->forward_comm(c);
#endif
}
inline void reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Compute *c)
{
#if JKRFLOW_LAMMPS_VERSION < 20220324
  comm->reverse_comm_compute(c);
#else
  comm->reverse_comm(c);
#endif
}
}  // namespace jkrflow
