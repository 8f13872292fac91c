// The jkrflow coupling protocol: what the DEM side (LAMMPS) and the CFD side (lesDemFoam) say
// to each other over their intercommunicator. Plain data only: no LAMMPS or OpenFOAM types.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace jkrflow {
namespace coupler {

/// Bumped whenever a message changes; both sides must speak the same version.
constexpr std::int32_t protocol_version = 6;   // 5: Setup carries the coupling scheme (lagged); 6: whether omega_f is used
/// 'JKRF': tells a jkrflow peer from a program that happens to send an int array first.
constexpr std::int32_t protocol_magic = 0x4A4B5246;

enum class Role : std::int32_t { dem = 1, cfd = 2 };

/// MPI tags of the protocol's messages.
enum Tag : int {
  tag_hello = 7001, tag_setup = 7002, tag_domain = 7003, tag_command = 7004, tag_processes = 7005, tag_ack = 7006
};

/// First message each side sends: who it is and how many ranks it runs on.
struct Hello {
  std::int32_t magic = protocol_magic;
  std::int32_t version = protocol_version;
  std::int32_t role = 0;      // Role
  std::int32_t nranks = 0;    // size of the sender's local communicator
};

const char *role_name(std::int32_t role);

/// Any failure of the coupling (protocol mismatch, peer that does not answer, failed spawn).
class CouplingError : public std::runtime_error {
 public:
  explicit CouplingError(const std::string &what) : std::runtime_error("cfd-coupler: " + what) {}
};

}  // namespace coupler
}  // namespace jkrflow
