/*---------------------------------------------------------------------------*\
Class
    Foam::demCoupling

Description
    The CFD side of a jkrflow CFD-DEM run: the session with the LAMMPS side
    (cfd-coupler/session.h), the particles sent to this rank, the fluid volume
    fraction alpha_f from each particle's volume divided into 29 sub-volumes
    (Zhao & Shan 2013; DESIGN-physics.md §7), the momentum source of the
    particles' interval-averaged forces, and the fluid samples (cell-point
    interpolated velocity and vorticity, the cell's alpha_f) sent back.

    Particles are located by walking from the cell found at the previous
    exchange (kept per particle ID), with an octree search as fallback.

SourceFiles
    demCoupling.C

\*---------------------------------------------------------------------------*/

#ifndef demCoupling_H
#define demCoupling_H

#include "fvCFD.H"
#include "meshSearch.H"

#include "jkrflow/coupler/session.h"

#include <unordered_map>

namespace Foam
{

class demCoupling
{
    const fvMesh& mesh_;
    jkrflow::coupler::CfdSession session_;
    jkrflow::coupler::Setup setup_;
    meshSearch search_;
    std::unordered_map<long, label> lastCell_;

    //- Particle copies received at the last exchange and their centre cells (-1: not here)
    std::vector<double> records_;
    labelList cells_;

    //- Fluid volume fraction, and the particles' interval-averaged fluid force per unit volume
    //  (the fluid's momentum source is minus it)
    volScalarField alpha_;
    volVectorField fParticles_;

    //- alpha_f is floored here (with a count in the log)
    scalar alphaMin_;

    //- Point values for the cell-point interpolation: inverse-distance averages of the cell
    //  values around each point, of the face values on wall-type patches, summed over every
    //  coupled copy of the point with syncTools (v1912's volPointInterpolation is wrong at points
    //  shared by a processorCyclic and another cyclic patch: up to 20x off in a test field)
    template<class Type>
    tmp<Field<Type>> pointValues(const GeometricField<Type, fvPatchField, volMesh>& psi) const;

public:

    //- Start the session: handshake, receive and check the setup against this case, answer
    demCoupling(const fvMesh& mesh, const dimensionedScalar& nu, MPI_Comm inter);

    const jkrflow::coupler::Setup& setup() const { return setup_; }
    const volScalarField& alpha() const { return alpha_; }
    scalar rhoF() const { return setup_.rho_f; }

    //- Wait for the next command (returns it and the DEM step)
    jkrflow::coupler::Command next(std::int64_t& step);

    //- Receive the particles, locate them, build alpha_f and the momentum source
    void receive();

    //- The particles' momentum source in U's equation, per unit fluid mass: -sum(F)/(rho_f V)
    //  (explicit: the fluid takes exactly the momentum the particles received); zero one-way
    tmp<volVectorField> source() const;

    //- Send the fluid samples at the particles
    void send(const volVectorField& U);

    //- Sum over all ranks of (1 - alpha_f) V_cell (the particle volume the mesh holds)
    scalar particleVolume() const;

    //- Append one line to <case>/jkrflow.dat (master): DEM step, time, the particle volume the
    //  mesh holds, the fluid momentum rho_f sum(U V) and rho_f sum(alpha_f U V) (17 digits)
    void log(std::int64_t step, const volVectorField& U) const;
};

} // End namespace Foam

#endif
