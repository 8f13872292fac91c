/*---------------------------------------------------------------------------*\
Class
    Foam::particleSmoothing

Description
    Spreads the particles' cell fields (volume fraction, force and drag coefficient per volume)
    over a filter wider than the particles, so that a particle larger than its cells does not see
    its own volume concentrated in them (the two-step filter of Capecelatro & Desjardins 2013,
    J. Comput. Phys. 238:1: deposit on the mesh, then diffuse implicitly).

    The diffusion dq/dtau = laplacian(q) run to tau = delta^2/(16 ln 2) spreads each deposit
    with the variance per direction of a Gaussian of full width at half maximum delta (delta is a
    variance-equivalent width: the 3-step kernel, ~(1 + r/l) e^{-r/l}, l = delta/sqrt(48 ln 2), is
    peakier, its own FWHM ~0.58 delta). It is taken in `steps` backward-Euler steps: one step's
    kernel is singular at its centre in 3-D (e^{-r/l}/r), a few approach the Gaussian. The
    Laplacian is Gauss linear uncorrected, whose matrix is an M-matrix on any mesh (non-negative
    fields stay so up to the solve's tolerance, then are clipped at 0); with zero-gradient walls
    and conformal coupled patches the integral of each field is kept to the solver's tolerance,
    and then to round-off by a correction (smooth()).

    constant/demCouplingProperties:
    \verbatim
    smoothing
    {
        width     0;       // delta (m); 0: no smoothing (the default)
        steps     3;       // backward-Euler steps
        tolerance 1e-8;    // of the PCG solves
    }
    \endverbatim

\*---------------------------------------------------------------------------*/

#ifndef particleSmoothing_H
#define particleSmoothing_H

#include "fvCFD.H"

namespace Foam
{

class particleSmoothing
{
    const fvMesh& mesh_;
    scalar width_;
    label steps_;
    scalar tolerance_;
    //- The field the diffusion solves for (zero-gradient at walls, coupled patches as the mesh's)
    mutable autoPtr<volScalarField> psi_;
    //- The diffusion coefficient tau/steps on the faces
    mutable autoPtr<surfaceScalarField> gamma_;

public:

    particleSmoothing(const fvMesh& mesh, const dictionary& props);

    bool active() const { return width_ > 0; }
    scalar width() const { return width_; }
    label steps() const { return steps_; }
    scalar tolerance() const { return tolerance_; }

    //- Smooth a cell field in place (values per cell volume: the integral sum(f V) is kept to
    //  round-off; nonNegative: a field >= 0, which stays so)
    void smooth(scalarField& f, bool nonNegative) const;
};

} // End namespace Foam

#endif
