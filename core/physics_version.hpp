// The physics version: which model a stored run's numbers come from. It, not
// the software version, enters a run's hash (studies/planner.cpp), so a store
// reuses a run exactly when the engine would compute the same thing again.
//
// Raise it in the commit that changes any result of an existing scene (a
// force, a probe, the integrator, a default): stored runs of the old model are
// then computed anew instead of reused. tests/test_physics_version.cpp holds
// short reference runs under the current version and fails when their results
// move while this number stays; docs/design.md, "The physics version", says
// how to update both together.
#pragma once

namespace dca::core {

inline constexpr int kPhysicsVersion = 5;

}  // namespace dca::core
