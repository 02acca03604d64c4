/* clutch.c - the launch clutch's state (MODELS.md 4.3, 5.3).
 *
 * Three states: locked (input and engine turn together; the engine's inertia adds to the mass
 * factor), slipping (the engine turns at its own speed and passes its torque; the slip power
 * T (w_e - w_c) is a loss; perf's launch phase holds the engine at the launch speed, the cycle
 * run's quasi-static step at idle speed), open (the engine idles decoupled; the brake takes the
 * whole demand). In a quasi-static step the state follows from the input speed and the demand
 * (pti_clutch_state_at): locked at or above idle speed, below it slipping when the wheels need
 * driving torque and open otherwise. In perf the state is the run's phase (PH_LAUNCH slipping,
 * PH_LOCKED, PH_SHIFT / PH_NEUTRAL open), changed by its events; its torque capacity is the
 * engine torque it passes (the clutch is never the limit).
 */
#include "components_inline.h"
#include "pt/pt_component.h"

int pt_clutch_state(double w_in_radps, double w_idle_radps, double t_wheel_nm)
{
    return (int)pti_clutch_state_at(w_in_radps, w_idle_radps, t_wheel_nm);
}
