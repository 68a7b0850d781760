// Energy bookkeeping. Stored energies are snapshots of the last step; the
// dissipated and supplied ones accumulate from when tracking was switched on.
// Kinetic energy is 1/2 m v(n-1/2).v(n+1/2), which the leapfrog scheme
// conserves exactly together with linear springs, so drift measures real error.
#pragma once

namespace grainlab {

struct EnergyLedger {
    // snapshots at the last step
    double kinetic = 0.0;
    double elastic = 0.0;             // contact springs: normal and shear
    double gravity_potential = 0.0;   // -sum m g.x
    // accumulated since tracking started
    double friction = 0.0;            // Coulomb slip
    double local_damping = 0.0;
    double viscous_damping = 0.0;
    double rolling = 0.0;             // plastic rolling (torque at its cap)
    double wall_work = 0.0;           // work done by moving walls on the bodies
    double boundary_work = 0.0;       // work done by held degrees of freedom and applied loads
    // stored energy when tracking started
    double initial_stored = 0.0;

    double stored() const { return kinetic + elastic + gravity_potential; }
    double dissipated() const { return friction + local_damping + viscous_damping + rolling; }
    double supplied() const { return wall_work + boundary_work; }
    // (stored - initial) + dissipated - supplied: zero for an exact balance.
    double imbalance() const { return stored() - initial_stored + dissipated() - supplied(); }
};

// Per-step sums the kernels add into when kTrackEnergy is on.
struct EnergyStep {
    double kinetic = 0.0, elastic = 0.0, gravity_potential = 0.0;
    double friction = 0.0, local_damping = 0.0, viscous_damping = 0.0, rolling = 0.0, boundary_work = 0.0,
           wall_work = 0.0;

    EnergyStep& operator+=(const EnergyStep& o) {
        kinetic += o.kinetic, elastic += o.elastic, gravity_potential += o.gravity_potential;
        friction += o.friction, local_damping += o.local_damping, viscous_damping += o.viscous_damping;
        rolling += o.rolling, boundary_work += o.boundary_work, wall_work += o.wall_work;
        return *this;
    }
};

}  // namespace grainlab
