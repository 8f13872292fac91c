/*---------------------------------------------------------------------------*\
Class
    Foam::functionObjects::demCouplingLog

Description
    The per-exchange log of the coupling (demCoupling), a function object run
    by the coupling after every exchange (execute, write) and at the end (end),
    not by the controlDict's list (whose objects run after each CFD step
    only). Selected by the log entry of constant/demCouplingProperties:
    \verbatim
    log { type demCouplingLog; }   // the default
    \endverbatim

    <case>/jkrflow.dat, one line per exchange (17 digits; the master): 0 the
    DEM step, 1 the time, 2 the particle volume the mesh holds
    sum((1 - alpha_f) V), 3-5 the fluid momentum rho_f sum(U V) and 6-8
    rho_f sum(alpha_f U V), 9-11 the pressure impulse on the particles' volume
    so far, 12 the fluid's kinetic energy rho_f sum(alpha_f |U|^2 V)/2, then the
    coupling's exchange values (demCoupling::exchangeValues): 13 sum(ddt(alpha) V),
    14 p at the reference cell, 15-17 the particles' momentum source of the step
    at U^n, 18 the CFD steps of this start, 19 max K dt, 20-22 the source at
    U^n+1.

    <case>/jkrflow_timing.dat at the end: the exchanges and the wall time of
    each phase (waiting for the DEM side, locating, alpha_f and source, fluid
    solve, sampling; the maximum over the CFD ranks) after the first exchange
    (which builds the search tree).

SourceFiles
    demCouplingLog.C

\*---------------------------------------------------------------------------*/

#ifndef functionObjects_demCouplingLog_H
#define functionObjects_demCouplingLog_H

#include "fvMeshFunctionObject.H"
#include "vector.H"

namespace Foam
{
namespace functionObjects
{

class demCouplingLog
:
    public fvMeshFunctionObject
{
    //- The velocity field's name (U)
    word UName_;

    //- This exchange's fluid integrals (execute): the particle volume, rho_f sum(U V),
    //  rho_f sum(alpha_f U V), rho_f sum(alpha_f |U|^2 V)/2
    scalar particleVolume_;
    Foam::vector momentum_;
    Foam::vector fluidMomentum_;
    scalar kineticEnergy_;

public:

    //- Runtime type information
    TypeName("demCouplingLog");

    demCouplingLog(const word& name, const Time& runTime, const dictionary& dict);

    virtual ~demCouplingLog() = default;

    virtual bool read(const dictionary& dict);

    //- The fluid integrals of this exchange (collective)
    virtual bool execute();

    //- Append this exchange's line to jkrflow.dat (master)
    virtual bool write();

    //- Write jkrflow_timing.dat (collective)
    virtual bool end();
};

} // End namespace functionObjects
} // End namespace Foam

#endif
