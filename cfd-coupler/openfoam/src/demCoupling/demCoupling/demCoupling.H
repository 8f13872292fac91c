/*---------------------------------------------------------------------------*\
Class
    Foam::demCoupling

Description
    The CFD side of a jkrflow CFD-DEM run, one exchange at a time: the
    commands of the DEM side (demCouplingConnection's session), the particles
    sent to this rank, located (particleLocator) and put on the mesh as the
    fluid volume fraction alpha_f and the particles' force and drag
    coefficient per volume (voidFraction), the particles' momentum source in
    the fluid's equation (momentumCoupling), the fluid samples sent back
    (fluidSampler), the fluid's clock (N DEM steps per CFD step), the writes
    LAMMPS asks for with their DEM step (<time>/uniform/jkrflowCoupling), and
    the per-exchange log (a function object, demCouplingLog).

    Settings: constant/demCouplingProperties (optional; every entry has a
    default, the solver echoes them all, and an unknown entry is an error):
    \verbatim
    momentumCoupling     implicit;    // or explicit (momentumCoupling)
    volumeFraction       divided;     // or centred (voidFraction)
    alphaMin             0.05;
    smoothing            { width 0; steps 3; tolerance 1e-8; }
    continuityCorrection yes;         // the momentum predictor's (UEqn.H)
    particleLocator      faceWalk;
    fluidSampler         cellPoint;
    sampling             local;       // or full (cellPointSampler)
    log                  { type demCouplingLog; }
    handshakeTimeout     300;         // s (demCouplingConnection)
    exchangeTimeout      300;
    disconnectTimeout    60;
    \endverbatim

    The solver's loop (lesDemFoam):
    \verbatim
    while (coupling.loop())        // the next exchange (false: LAMMPS stops)
    {
        coupling.receive();        // particles, alpha_f, the solver's alpha
        if (coupling.stepping())
        {
            coupling.startStep();  // the momentum source at U^n
            // ... the fluid step, with coupling.momentum().SU(U) ...
            coupling.finishStep(); // write times and the function objects
        }
        coupling.send();           // the samples, the log line
    }
    coupling.end();
    \endverbatim

SourceFiles
    demCoupling.C

\*---------------------------------------------------------------------------*/

#ifndef demCoupling_H
#define demCoupling_H

#include "fvCFD.H"
#include "functionObject.H"
#include "demCouplingConnection.H"
#include "demParticles.H"
#include "particleLocator.H"
#include "voidFraction.H"
#include "momentumCoupling.H"
#include "fluidSampler.H"

#include "jkrflow/coupler/session.h"

#include <cstdint>
#include <vector>

namespace Foam
{

class demCoupling
:
    public regIOobject
{
    jkrflow::coupler::CfdSession& session_;
    const jkrflow::coupler::Setup setup_;
    Time& runTime_;
    const fvMesh& mesh_;

    //- The solver's fields: the velocity, the pressure (and its reference cell), the fluid volume
    //  fraction in its equations with its flux alpha_f phi, and phi
    volVectorField& U_;
    const volScalarField& p_;
    const label pRefCell_;
    volScalarField& alpha_;
    surfaceScalarField& alphaPhi_;
    const surfaceScalarField& phi_;

    //- alpha's stored levels hold this run's particles (read from the start time of a LAMMPS
    //  restart); otherwise they are set at the first exchange
    bool alphaHistory_;

    //- The DEM step each time folder's fields belong to: <time>/uniform/jkrflowCoupling
    IOdictionary state_;

    //- constant/demCouplingProperties
    IOdictionary dict_;

    scalar handshakeTimeout_, exchangeTimeout_, disconnectTimeout_;
    bool continuityCorrection_;

    demParticles particles_;
    autoPtr<particleLocator> locator_;
    autoPtr<voidFraction> voidFraction_;
    autoPtr<momentumCoupling> momentum_;
    autoPtr<fluidSampler> sampler_;
    autoPtr<functionObject> log_;

    //- The exchange: its DEM step, whether it steps the fluid and whether the samples went first
    //  (lagged); the DEM step at the start, the CFD steps since, the time index last written
    std::int64_t step_;
    bool advance_;
    bool sentFirst_;
    const std::int64_t step0_;
    label steps_;
    label lastWritten_;
    scalar CoWarned_;
    bool laggedWarned_;

    //- The pressure impulse on the particles' volume so far (finishStep)
    Foam::vector pressureImpulse_;

    //- This exchange's values after the log's fluid integrals (demCouplingLog: columns 13-22)
    std::vector<double> exchangeValues_;
    Foam::vector sourceStart_;

    //- Wall time (s) of this rank: locating, alpha_f and source, the fluid step (with its writes and
    //  function objects), sampling, and the DEM side's wait at the first exchange (not counted: it
    //  builds the search tree); the start of the step
    double tLocate_, tAlpha_, tSolve_, tSample_, waitFirst_, tStep_;

    void recordDemStep(const std::int64_t demStep);
    void sendSamples(const volVectorField& U);

public:

    //- Runtime type information
    TypeName("demCoupling");

    //- Read the settings, check the setup against this case and answer it (the connection's
    //  startError, found before, is the refusal); set the fluid's clock to the DEM side's
    demCoupling
    (
        demCouplingConnection& connection,
        Time& runTime,
        const fvMesh& mesh,
        const dimensionedScalar& nu,
        volVectorField& U,
        const volScalarField& p,
        const label pRefCell,
        volScalarField& alpha,
        surfaceScalarField& alphaPhi,
        const surfaceScalarField& phi,
        const bool alphaHistory
    );

    virtual ~demCoupling() = default;

    // The settings

        bool twoWay() const { return setup_.two_way != 0; }
        //- Take the continuity residual off the momentum predictor (two-way only)
        bool continuityCorrection() const { return twoWay() && continuityCorrection_; }
        scalar rhoF() const { return setup_.rho_f; }
        scalar disconnectTimeout() const { return disconnectTimeout_; }
        const momentumCoupling& momentum() const { return momentum_(); }

    // The loop

        //- Wait for the next exchange: false when LAMMPS stops. A write command (LAMMPS writes a
        //  restart file) is answered here; a step advances the time (checked against the DEM's).
        bool loop();

        //- This exchange steps the fluid
        bool stepping() const { return advance_; }

        //- Receive the particles: locate them, alpha_f and the particles' fields; two-way, the
        //  solver's alpha (at a fresh start with its old levels); lagged: send the samples now
        void receive();

        //- Before the fluid step: the momentum source at U^n
        void startStep();

        //- After the fluid step: the source at U^n+1, the pressure impulse, the write (at write
        //  times and when LAMMPS asks) and the controlDict's function objects
        void finishStep();

        //- Warn when the Courant number exceeds maxCo (again only when it grows by 25 %)
        void checkCourant(const scalar CoNum, const scalar maxCo);

        //- Send the samples (unless sent before the step) and log the exchange
        void send();

        //- After the last exchange: the fields written (if not yet), the log's end, the ack
        void end();

    // For the log (demCouplingLog)

        std::int64_t demStep() const { return step_; }
        const volScalarField& particleAlpha() const { return voidFraction_->alpha(); }
        scalar particleVolume() const { return voidFraction_->particleVolume(); }
        const Foam::vector& pressureImpulse() const { return pressureImpulse_; }
        //- sum(ddt(alpha) V), p at the reference cell, the particles' source at U^n (3), the CFD
        //  steps of this start, max K dt, the source at U^n+1 (3)
        const std::vector<double>& exchangeValues() const { return exchangeValues_; }
        //- This rank's wall times (s) after the first exchange: waiting for the DEM side,
        //  locating, alpha_f and source, fluid solve, sampling
        FixedList<double, 5> phaseTimes() const;
        long exchangesAfterFirst() const { return session_.timings().exchanges - 1; }

    //- Nothing is written (a registered object only, for the log to find)
    virtual bool writeData(Ostream&) const { return true; }
};

} // End namespace Foam

#endif
