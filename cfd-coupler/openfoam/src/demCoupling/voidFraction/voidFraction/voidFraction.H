/*---------------------------------------------------------------------------*\
Class
    Foam::voidFraction

Description
    The particles' fields on the mesh at an exchange: the fluid volume
    fraction alpha_f = 1 - (particle volume in the cell)/V, and the particles'
    interval-averaged force and drag coefficient per unit volume (the
    momentum coupling's input). How a particle's volume, force and drag
    coefficient are put into the cells is the run-time selected part, by the
    keyword volumeFraction of constant/demCouplingProperties:
    \verbatim
    volumeFraction divided;   // the default: 29 sub-volumes (Zhao & Shan 2013)
    volumeFraction centred;   // all of it in the cell of the centre
    alphaMin       0.05;      // alpha_f is floored here, with a warning count
    smoothing { width 0; steps 3; tolerance 1e-8; }   // particleSmoothing (off)
    \endverbatim

    The deposits may then be spread by a filter (particleSmoothing), and
    alpha_f is floored at alphaMin.

SourceFiles
    voidFraction.C
    voidFractionNew.C

\*---------------------------------------------------------------------------*/

#ifndef voidFraction_H
#define voidFraction_H

#include "fvCFD.H"
#include "runTimeSelectionTables.H"
#include "demParticles.H"
#include "particleLocator.H"
#include "particleSmoothing.H"

namespace Foam
{

class voidFraction
{
protected:

    const fvMesh& mesh_;

    //- alpha_f is floored here (with a count in the log)
    scalar alphaMin_;

    //- The filter of the particle fields (smoothing: off by default)
    particleSmoothing smoothing_;

    //- Fluid volume fraction of the particles' deposited volumes, the particles' interval-averaged
    //  fluid force per unit volume (the fluid's momentum source is minus it), and the sum of their
    //  drag responses k phi(dt k/m) (F_drag = k (u_f - v); fix cfd/couple) per unit volume
    volScalarField alpha_;
    volVectorField fParticles_;
    volScalarField kParticles_;

    //- This exchange's deposits per cell: volume, force, drag coefficient
    scalarField Vp_;
    vectorField Fp_;
    scalarField Kp_;

    //- Particles whose volume exceeds their centre cell's (warned once, without smoothing)
    label larger_;
    bool warnedLarge_;
    label floored_;

    //- A particle's volume, force and drag coefficient go in nShares equal shares (the divided
    //  volume's 29 sub-volumes); a particle put whole in one cell adds all of them, so that a
    //  sphere inside one cell gets the same numbers whatever the method
    static const int nShares = 29;

    //- Deposit each particle held here (particles.cell(k) >= 0) into Vp_, Fp_, Kp_
    virtual void depositParticles(const demParticles& particles, const particleLocator& locator) = 0;

    //- After the deposit: what the ranks must settle between them (default: nothing)
    virtual void completeDeposits(const demParticles& particles);

public:

    //- Runtime type information
    TypeName("voidFraction");

    declareRunTimeSelectionTable
    (
        autoPtr,
        voidFraction,
        dictionary,
        (const fvMesh& mesh, const dictionary& dict),
        (mesh, dict)
    );

    voidFraction(const fvMesh& mesh, const dictionary& dict);

    //- The type named by `volumeFraction` in dict (default divided)
    static autoPtr<voidFraction> New(const fvMesh& mesh, const dictionary& dict);

    virtual ~voidFraction() = default;

    //- Deposit this exchange's particles (their cells found: particles.cell)
    void deposit(const demParticles& particles, const particleLocator& locator);

    //- From the deposits: alpha_f (floored at alphaMin), the force and drag coefficient per
    //  volume, smoothed if asked; twoWay false: only the volume is smoothed (the fluid takes no
    //  source)
    void correct(const demParticles& particles, const bool twoWay);

    //- Warn about floored cells and (once) particles larger than their cells (collective)
    void report();

    const volScalarField& alpha() const { return alpha_; }
    const volVectorField& force() const { return fParticles_; }
    const volScalarField& dragCoeff() const { return kParticles_; }
    scalar alphaMin() const { return alphaMin_; }
    const particleSmoothing& smoothing() const { return smoothing_; }

    //- Sum over all ranks of (1 - alpha_f) V_cell (the particle volume the mesh holds)
    scalar particleVolume() const;

    //- Its settings, for the solver's echo ("; key value" each)
    virtual void writeSettings(Ostream& os) const;
};

} // End namespace Foam

#endif
