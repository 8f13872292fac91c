/*---------------------------------------------------------------------------*\
Class
    Foam::demCouplingConnection

Description
    The solver's link to the DEM side that started it (LAMMPS's fix
    cfd/couple, option -coupled): MPI up before OpenFOAM's argList where
    OpenFOAM does not start it (one CFD rank, no -parallel), the handshake
    and the setup (time steps, box, fluid properties) before the case is read,
    the Time of the run (a LAMMPS restart names the time folder to start
    from), and the disconnect at the end.

    The handshake comes before the case is read: from then on the DEM side
    watches this process, so a case that fails to read (a missing field, a bad
    dictionary) ends the LAMMPS run at once. Its timeouts are read from
    constant/demCouplingProperties before that (demCoupling checks and echoes
    them; a file that does not read leaves the defaults here, and demCoupling
    names its error):
    \verbatim
    handshakeTimeout  300;   // s: the DEM side's hello and setup
    exchangeTimeout   300;   // s: every later wait (at least fix cfd/couple's idle timeout)
    disconnectTimeout 60;    // s: the disconnect at the end
    \endverbatim

SourceFiles
    demCouplingConnection.C

\*---------------------------------------------------------------------------*/

#ifndef demCouplingConnection_H
#define demCouplingConnection_H

#include "argList.H"
#include "Time.H"
#include "autoPtr.H"

#include "jkrflow/coupler/session.h"

#include <mpi.h>

#include <memory>
#include <string>

namespace Foam
{

class demCouplingConnection
{
    bool coupled_;
    bool ownMpi_;
    MPI_Comm inter_;
    std::unique_ptr<jkrflow::coupler::CfdSession> session_;
    jkrflow::coupler::Setup setup_;
    //- A reason to refuse the setup found before the coupling is built (the start time)
    std::string startError_;

    //- The timeouts the handshake and the session wait with (s), and why the case's coupling
    //  dictionary could not give them before the case was read (empty: it did, or has none)
    scalar handshakeTimeout_, exchangeTimeout_;
    std::string timeoutsError_;

public:

    //- The timeouts' defaults (s)
    static const scalar handshakeTimeoutDefault;
    static const scalar exchangeTimeoutDefault;
    static const scalar disconnectTimeoutDefault;

    //- Before the argList: whether the arguments ask for a coupled run (-coupled), and MPI
    //  started for one without -parallel (one CFD rank; with -parallel OpenFOAM starts it)
    demCouplingConnection(int& argc, char**& argv);

    //- Coupled: shake hands with the DEM side and take its setup (exits naming the cause)
    void connect(const argList& args);

    //- The Time of the run: the case's own (controlDict startFrom), or when LAMMPS continues a
    //  coupled run from its restart file, the time folder written with that file (a missing one
    //  is the startError)
    autoPtr<Time> createTime(const argList& args);

    bool coupled() const { return coupled_; }
    jkrflow::coupler::CfdSession& session() { return *session_; }
    const jkrflow::coupler::Setup& setup() const { return setup_; }
    const std::string& startError() const { return startError_; }
    scalar handshakeTimeout() const { return handshakeTimeout_; }
    scalar exchangeTimeout() const { return exchangeTimeout_; }
    const std::string& timeoutsError() const { return timeoutsError_; }

    //- End the session and disconnect (collective; guarded by `timeout` s), then end MPI if it
    //  was started here
    void close(const scalar timeout);
};

} // End namespace Foam

#endif
