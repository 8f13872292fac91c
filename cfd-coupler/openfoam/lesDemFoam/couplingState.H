// The DEM step the fields of each time folder belong to: <time>/uniform/jkrflowCoupling, written
// with the fields. At the start it tells whether the case's fields are those of the particles:
// a LAMMPS run that continues from a restart file must find the step of that file, and a fresh
// LAMMPS run on the fields of an earlier coupled run is told so (alpha and the flow hold the
// effect of other particles).
IOdictionary couplingState
(
    IOobject
    (
        "jkrflowCoupling", runTime.timeName(), "uniform", runTime,
        IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE
    )
);
auto recordDemStep = [&couplingState](std::int64_t demStep)
{
    couplingState.set("demStep", Foam::string(std::to_string(demStep)));
};
{
    const bool recorded = couplingState.found("demStep");
    const std::int64_t written = recorded ? std::stoll(couplingState.get<Foam::string>("demStep")) : -1;
    if (setup.restarted && startError.empty() && written != setup.step)
    {
        startError = "the fields of time " + runTime.timeName() + " were written at DEM step "
            + (recorded ? std::to_string(written) : std::string("(none recorded)"))
            + ", but LAMMPS continues from its restart file at DEM step " + std::to_string(setup.step);
    }
    if (!setup.restarted && recorded)
    {
        WarningInFunction
            << "the fields of time " << runTime.timeName() << " are those of a coupled run at DEM step "
            << label(written) << ", and LAMMPS starts afresh at step " << label(setup.step)
            << ": the flow and alpha_f start from the earlier particles' (start from a single-phase time"
            << " for a new run)" << endl;
    }
    // One verdict for all CFD ranks: the first reason any of them found (this dictionary is a
    // global object, read from the master's copy, so all see the same step; startError may still
    // differ by rank).
    startError = jkrflowFirstError(startError);
}
