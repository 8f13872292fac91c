/*---------------------------------------------------------------------------*\
Class
    Foam::demCoupling

Description
    The CFD side of a jkrflow CFD-DEM run: the session with the LAMMPS side
    (cfd-coupler/session.h), the particles sent to this rank, the fluid volume
    fraction alpha_f from each particle's volume divided into 29 sub-volumes
    (Zhao & Shan 2013), the momentum source of the
    particles' interval-averaged forces, and the fluid samples (cell-point
    interpolated velocity and vorticity, the cell's alpha_f) sent back.

    Particles are located by walking from the cell found at the previous
    exchange (kept per particle ID), with an octree search as fallback; the
    walk and the interpolation read the packed face planes of cellFacePlanes.

SourceFiles
    demCoupling.C

\*---------------------------------------------------------------------------*/

#ifndef demCoupling_H
#define demCoupling_H

#include "fvCFD.H"
#include "meshSearch.H"
#include "cellFacePlanes.H"
#include "particleSmoothing.H"

#include "jkrflow/coupler/session.h"

#include <unordered_map>

namespace Foam
{

//- The first non-empty of the messages of all ranks of MPI_COMM_WORLD (collective)
std::string jkrflowFirstError(const std::string& mine);

//- A number with all its digits (17 significant)
std::string jkrflowNumber(double x);

class demCoupling
{
    const fvMesh& mesh_;
    jkrflow::coupler::CfdSession& session_;
    const jkrflow::coupler::Setup setup_;
    meshSearch search_;
    cellFacePlanes planes_;

    //- Each particle's cell at the last exchange: by ID in a vector for LAMMPS's dense IDs
    //  (below denseIds), in a map for any others
    static constexpr long denseIds = 1L << 24;
    std::vector<label> lastCellById_;
    std::unordered_map<long, label> lastCell_;
    label seedCell(long id) const;
    void rememberCell(long id, label c);

    //- Particle copies received at the last exchange and their centre cells (-1: not here)
    std::vector<double> records_;
    labelList cells_;

    //- Fluid volume fraction of the particles' divided volumes, the particles' interval-averaged
    //  fluid force per unit volume (the fluid's momentum source is minus it), and the sum of their
    //  drag responses k phi(dt k/m) (F_drag = k (u_f - v); fix cfd/couple) per unit volume
    volScalarField alpha_;
    volVectorField fParticles_;
    volScalarField kParticles_;

    //- Momentum coupling (constant/demCouplingProperties, momentumCoupling): explicit, the fluid
    //  takes exactly -sum(F); or implicit, -sum(F) - K (U - U^n) with K = sum(k)/(rho_f V) taken
    //  implicitly in U: the source is exactly -sum(F) at the current U^n, in F's own direction
    //  (lift included), and the drag part relaxes U towards the particles as the drag law says,
    //  stable for any CFD step; momentum is conserved to K (U^n+1 - U^n) dt per step
    bool implicit_;
    mutable bool warnedExplicit_ = false;
    //- Warned that particles are larger than their cells (without smoothing)
    bool warnedLarge_ = false;

    //- Take the continuity residual off the momentum predictor (continuityCorrection, UEqn.H)
    bool continuityCorrection_;
    //- volumeFraction centred: each particle's whole volume (and force) in its centre's cell,
    //  instead of the 29 divided sub-volumes (the paper's, Zhao & Shan)
    bool centred_;

    //- The pressure impulse on the particles' volume so far (addPressureImpulse)
    Foam::vector pressureImpulse_ = Foam::vector::zero;

    //- alpha_f is floored here (with a count in the log)
    scalar alphaMin_;

    //- The filter of the particle fields (constant/demCouplingProperties, smoothing: off by default)
    autoPtr<particleSmoothing> smoothing_;

    //- Wall time (s) of this rank: locating, alpha_f and source, sampling (interpolation), and
    //  the DEM side's wait at the first exchange (not counted: it builds the search tree)
    double tLocate_ = 0, tAlpha_ = 0, tSample_ = 0, waitFirst_ = -1;

    //- Point values for the cell-point interpolation: inverse-distance averages of the cell
    //  values around each point, of the face values on wall-type patches, summed over every
    //  coupled copy of the point with syncTools (v1912's volPointInterpolation is wrong at points
    //  shared by a processorCyclic and another cyclic patch: up to 20x off in a test field)
    template<class Type>
    tmp<Field<Type>> pointValues(const GeometricField<Type, fvPatchField, volMesh>& psi) const;

    //- The point values' sources (cells, or nCells + boundary face index) and weights, built once,
    //  compressed: point p's are [pointStart_[p], pointStart_[p + 1]) of pointSource_ and
    //  pointWeight_ (one block each, so that a sweep over points reads memory in order)
    mutable labelList pointStart_;
    mutable labelList pointSource_;
    mutable scalarList pointWeight_;
    void buildPointWeights() const;

    //- Sampling (constant/demCouplingProperties, sampling): local, the point values only at the
    //  particles' tet vertices (and the coupled points some rank needs), and the vorticity only at the cells they
    //  read (the work scales with the particles); full, every point and fvc::curl(U) on the whole
    //  mesh (the reference: the same numbers, tested)
    bool localSampling_;
    mutable labelList coupledPoints_;
    mutable vectorField pointU_, pointW_;
    mutable boolList pointNeeded_;
    mutable labelList cellSlot_;
    mutable DynamicList<Foam::vector> cellW_;
    mutable DynamicList<label> cellsTouched_;
    //- The vorticity of cell c, evaluated once per sampling
    template<class Evaluator>
    const Foam::vector& cellVorticity(Evaluator& vorticity, label c) const;
    //- pointU_ and pointW_ at the points `needed` (which hold every coupled point any rank
    //  needs), synchronised
    template<class Evaluator>
    void localPointValues
    (
        const volVectorField& U,
        Evaluator& vorticity,
        const std::vector<label>& needed,
        const bool withVorticity
    ) const;

public:

    //- Check the setup (received by the caller) against this case and answer it; `error`: a
    //  reason found before (the start time), sent as the refusal
    demCoupling
    (
        const fvMesh& mesh,
        const dimensionedScalar& nu,
        jkrflow::coupler::CfdSession& session,
        const jkrflow::coupler::Setup& setup,
        std::string error
    );

    const jkrflow::coupler::Setup& setup() const { return setup_; }
    bool continuityCorrection() const { return continuityCorrection_; }
    const volScalarField& alpha() const { return alpha_; }
    scalar rhoF() const { return setup_.rho_f; }

    //- Wait for the next command (returns it and the DEM step)
    jkrflow::coupler::Command next(std::int64_t& step);

    //- Receive the particles, locate them, build alpha_f and the momentum source
    void receive();

    //- The particles' momentum source in U's equation, per unit fluid mass: S - K U with S set
    //  in `explicitPart` and K (1/s, taken implicitly) in `implicitCoeff`; zero one-way
    void sources(const volVectorField& U, volVectorField& explicitPart, volScalarField& implicitCoeff) const;

    //- Send the fluid samples at the particles
    void send(const volVectorField& U);

    //- Sum over all ranks of (1 - alpha_f) V_cell (the particle volume the mesh holds)
    scalar particleVolume() const;

    //- After a two-way fluid step: add dt rho_f sum((1 - alpha) grad(p) V), the impulse of the
    //  pressure gradient on the particles' volume. Model A gives -alpha grad p to the fluid and
    //  nothing to the particles (the paper's eq. 7), so this is what total momentum gains besides
    //  the exchange (sum(grad(p) V) = 0 in a closed periodic box).
    void addPressureImpulse(const volScalarField& alpha, const volScalarField& p);

    //- The particles' momentum source rho_f sum((S - K U) V) at the U given (the current one before
    //  the fluid step: minus the particles' interval-averaged force, implicit or explicit)
    Foam::vector sourceAt(const volVectorField& U, const volVectorField& S, const volScalarField& K) const;

    //- Append one line to <case>/jkrflow.dat (master): DEM step, time, the particle volume the
    //  mesh holds, the fluid momentum rho_f sum(U V) and rho_f sum(alpha_f U V), the pressure
    //  impulse so far (addPressureImpulse), the fluid's kinetic energy rho_f sum(alpha_f |U|^2 V)/2,
    //  then the caller's `extra` values (lesDemFoam.C: sum(ddt(alpha) V), p at the reference cell,
    //  the particles' momentum source of the step) (17 digits)
    void log(std::int64_t step, const volVectorField& U, const std::vector<double>& extra) const;

    //- Write <case>/jkrflow_timing.dat (master; the maximum over ranks of each phase): exchanges,
    //  waiting for the DEM side, locating, alpha_f + source, fluid solve, sampling, in seconds,
    //  from the end of the first exchange on (the first builds the search tree)
    void writeTimings(double tSolve) const;
};

} // End namespace Foam

#endif
