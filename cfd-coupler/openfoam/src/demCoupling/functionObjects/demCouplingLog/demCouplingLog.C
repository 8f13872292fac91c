/*---------------------------------------------------------------------------*\
    demCouplingLog: the coupling's per-exchange log (see demCouplingLog.H).
\*---------------------------------------------------------------------------*/

#include "demCouplingLog.H"
#include "demCoupling.H"
#include "addToRunTimeSelectionTable.H"

#include <mpi.h>

#include <cstdio>

namespace Foam
{
namespace functionObjects
{
    defineTypeNameAndDebug(demCouplingLog, 0);
    addToRunTimeSelectionTable(functionObject, demCouplingLog, dictionary);
}
}


Foam::functionObjects::demCouplingLog::demCouplingLog
(
    const word& name,
    const Time& runTime,
    const dictionary& dict
)
:
    fvMeshFunctionObject(name, runTime, dict),
    UName_("U"),
    particleVolume_(0),
    momentum_(Zero),
    fluidMomentum_(Zero),
    kineticEnergy_(0)
{
    read(dict);
}


bool Foam::functionObjects::demCouplingLog::read(const dictionary& dict)
{
    fvMeshFunctionObject::read(dict);
    UName_ = dict.lookupOrDefault<word>("U", "U");
    return true;
}


bool Foam::functionObjects::demCouplingLog::execute()
{
    if (!mesh_.foundObject<demCoupling>(demCoupling::typeName))
    {
        FatalErrorInFunction << "demCouplingLog logs a coupled lesDemFoam run's exchanges: name it in the"
            << " log entry of constant/demCouplingProperties, not in controlDict's functions" << exit(FatalError);
    }
    const demCoupling& coupling = mesh_.lookupObject<demCoupling>(demCoupling::typeName);
    const volVectorField& U = mesh_.lookupObject<volVectorField>(UName_);
    const volScalarField& alpha = coupling.particleAlpha();
    const scalar rho = coupling.rhoF();
    const scalarField& V = mesh_.V().field();
    momentum_ = rho*gSum(U.primitiveField()*V);
    fluidMomentum_ = rho*gSum(alpha.primitiveField()*U.primitiveField()*V);
    kineticEnergy_ = 0.5*rho*gSum(alpha.primitiveField()*magSqr(U.primitiveField())*V);
    particleVolume_ = coupling.particleVolume();
    return true;
}


bool Foam::functionObjects::demCouplingLog::write()
{
    if (!Pstream::master()) return true;
    const demCoupling& coupling = mesh_.lookupObject<demCoupling>(demCoupling::typeName);
    const fileName path = time_.rootPath()/time_.globalCaseName()/"jkrflow.dat";
    if (FILE* f = std::fopen(path.c_str(), "a"))
    {
        const Foam::vector& P = momentum_;
        const Foam::vector& Pa = fluidMomentum_;
        const Foam::vector& I = coupling.pressureImpulse();
        std::fprintf(f, "%lld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g",
                     (long long) coupling.demStep(), time_.value(), particleVolume_, P[0], P[1], P[2], Pa[0],
                     Pa[1], Pa[2], I[0], I[1], I[2], kineticEnergy_);
        for (const double x : coupling.exchangeValues()) std::fprintf(f, " %.17g", x);
        std::fprintf(f, "\n");
        std::fclose(f);
    }
    return true;
}


bool Foam::functionObjects::demCouplingLog::end()
{
    const demCoupling& coupling = mesh_.lookupObject<demCoupling>(demCoupling::typeName);
    const FixedList<double, 5> t = coupling.phaseTimes();
    double tmax[5];
    MPI_Reduce(t.cdata(), tmax, 5, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    if (!Pstream::master()) return true;
    const fileName path = time_.rootPath()/time_.globalCaseName()/"jkrflow_timing.dat";
    if (FILE* f = std::fopen(path.c_str(), "w"))
    {
        std::fprintf(f, "# exchanges wait_dem locate alpha_source solve sample  (s, max over %d CFD ranks, "
                     "after the first exchange)\n%ld", Pstream::nProcs(), coupling.exchangesAfterFirst());
        for (double v : tmax) std::fprintf(f, " %.6g", v);
        std::fprintf(f, "\n");
        std::fclose(f);
    }
    return true;
}
