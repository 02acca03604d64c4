/* fastsim_curve.h - FASTSim's engine efficiency curve as its model reads it, for the native
 * model's fuel map synthesised from an imported file (vehicle/model.c). */
#ifndef PT_FASTSIM_CURVE_H
#define PT_FASTSIM_CURVE_H

#include "pt/pt_fastsim_def.h"

/* The 12 breakpoints (output power / fc_max_kw) and efficiencies of the `fastsim:` section:
 * fc_pwr_out_perc and fc_eff_map when given, FASTSim's fixed points and the built-in curve of
 * fc_eff_type otherwise. Both arrays have PT_FASTSIM_FC_POINTS values. */
void pti_fastsim_fc_curve(const pt_fastsim_def *def, const double **frac, const double **eff);

#endif
