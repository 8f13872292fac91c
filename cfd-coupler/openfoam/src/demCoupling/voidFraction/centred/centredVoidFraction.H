/*---------------------------------------------------------------------------*\
Class
    Foam::centredVoidFraction

Description
    volumeFraction centred: each particle's whole volume, force and drag
    coefficient in the cell of its centre (the common "particle-in-cell"
    choice; for comparison with divided, examples/pipe/REPRODUCTION.md). A
    rank that does not hold the centre (a particle routed here for its
    neighbourhood) adds nothing: the centre's rank adds it all.

SourceFiles
    centredVoidFraction.C

\*---------------------------------------------------------------------------*/

#ifndef centredVoidFraction_H
#define centredVoidFraction_H

#include "voidFraction.H"

namespace Foam
{

class centredVoidFraction
:
    public voidFraction
{
protected:

    virtual void depositParticles(const demParticles& particles, const particleLocator& locator);

public:

    //- Runtime type information
    TypeName("centred");

    centredVoidFraction(const fvMesh& mesh, const dictionary& dict);

    virtual ~centredVoidFraction() = default;
};

} // End namespace Foam

#endif
