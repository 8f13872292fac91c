// The Time of the run. Standalone it is the case's own. Coupled, it is built from the case's
// controlDict with two changes:
//   deltaT = N dt_DEM, the coupled step, so that the "previous step" the backward scheme takes at
//     the first step (OpenFOAM's saved deltaT) is the coupled one and not the controlDict's;
//   when LAMMPS continues a coupled run from a restart file, startFrom startTime at the time this
//     solver wrote with that restart file (setup.cfd_time): latestTime may be later (the run went
//     on after the restart was written) and would not match the particles. A missing time
//     (purged, removed) is the reason the setup is refused (startError).
std::string startError;
autoPtr<Foam::Time> runTimePtr;
if (coupled)
{
    dictionary control(IFstream(args.rootPath()/args.globalCaseName()/"system"/Foam::Time::controlDictName)());
    control.set("deltaT", setup.steps_per_exchange*setup.dt_dem);
    if (setup.restarted)
    {
        const instantList times = Foam::Time::findTimes(args.path());
        const scalar tol = 1e-9*setup.steps_per_exchange*setup.dt_dem;
        word found;
        forAll(times, i)
        {
            if (mag(times[i].value() - setup.cfd_time) <= tol) found = times[i].name();
        }
        if (found.empty())
        {
            startError = "the fields written with the LAMMPS restart file (DEM step " + std::to_string(setup.step)
                + ", CFD time " + std::to_string(setup.cfd_time) + ") are not in the case " + args.path()
                + " (removed, or purged: purgeWrite in system/controlDict)";
        }
        else
        {
            Info<< "jkrflow coupling: LAMMPS continues from its restart file at DEM step " << label(setup.step)
                << ": starting from time " << found << " (not the case's startFrom)" << nl << endl;
            control.set("startFrom", word("startTime"));
            control.set("startTime", readScalar(IStringStream(found)()));
        }
    }
    Info<< "Create time\n" << endl;
    runTimePtr.reset(new Foam::Time(control, args.rootPath(), args.caseName()));
}
else
{
    Info<< "Create time\n" << endl;
    runTimePtr.reset(new Foam::Time(Foam::Time::controlDictName, args));
}
Foam::Time& runTime = runTimePtr();
