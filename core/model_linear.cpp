// The linear model (PFC's linear with rrlinear rolling resistance): linear
// normal spring, linear shear spring with Coulomb slip, elastic-perfectly-
// plastic rolling resistance, viscous normal dashpot.
#include "core/contact_kernel_impl.hpp"
#include "core/contact_models.hpp"

namespace grainlab {

const ContactModel& linear_model() {
    using Law = ModelLaw<LinearNormal, CoulombShear, RollingResistance, ViscousDamping>;
    static const ContactModel model = make_model<Law>(
        "linear", "linear normal and shear springs (per body, in series), Coulomb slip, rolling resistance, dashpot");
    return model;
}

}  // namespace grainlab
