/*---------------------------------------------------------------------------*\
Class
    Foam::demParticles

Description
    The particle copies the DEM side sent to this rank at one exchange (the
    coupler's records: ID, position, radius, interval-averaged force and drag
    coefficient, jkrflow/coupler/layout.h), with what the coupling finds for
    each: its centre wrapped into the periodic box, its cell here (-1: not
    here) and the centre's clearance to that cell's face planes.

SourceFiles
    demParticles.C

\*---------------------------------------------------------------------------*/

#ifndef demParticles_H
#define demParticles_H

#include "primitiveFields.H"
#include "labelList.H"
#include "pointField.H"

#include "jkrflow/coupler/layout.h"
#include "jkrflow/coupler/session.h"

#include <vector>

namespace Foam
{

class demParticles
{
    //- The DEM box and its periodic directions (positions are wrapped into it)
    double lo_[3], hi_[3];
    bool periodic_[3];

    std::vector<double> records_;
    pointField positions_;
    labelList cells_;
    scalarField clearance_;

    const double* record(const label k) const
    {
        return &records_[std::size_t(k)*jkrflow::coupler::particle_width];
    }

public:

    explicit demParticles(const jkrflow::coupler::Setup& setup);

    //- Take the records of this exchange (cells unknown: -1)
    void reset(const std::vector<double>& records);

    label size() const { return cells_.size(); }

    long id(const label k) const { return long(record(k)[jkrflow::coupler::p_id]); }
    scalar radius(const label k) const { return record(k)[jkrflow::coupler::p_radius]; }
    //- The interval-averaged fluid force on the particle
    Foam::vector force(const label k) const
    {
        const double* r = record(k);
        return Foam::vector(r[jkrflow::coupler::p_fx], r[jkrflow::coupler::p_fy], r[jkrflow::coupler::p_fz]);
    }
    //- Its interval-averaged drag coefficient k (F_drag = k (u_f - v))
    scalar dragCoeff(const label k) const { return record(k)[jkrflow::coupler::p_k]; }

    //- The centre, wrapped into the periodic box
    const point& position(const label k) const { return positions_[k]; }

    //- p wrapped into the box along its periodic directions
    point wrap(point p) const;

    label cell(const label k) const { return cells_[k]; }
    const labelList& cells() const { return cells_; }
    //- The centre's distance to the nearest face plane of its cell (negative: unknown)
    scalar clearance(const label k) const { return clearance_[k]; }
    void setCell(const label k, const label c, const scalar clearance)
    {
        cells_[k] = c;
        clearance_[k] = clearance;
    }
};

} // End namespace Foam

#endif
