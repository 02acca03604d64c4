/* pt.h - the ptsim umbrella header: every public header of the library. */
#ifndef PT_H
#define PT_H

#include "pt/pt_status.h"
#include "pt/pt_alloc.h"
#include "pt/pt_units.h"
#include "pt/pt_table.h"
#include "pt/pt_series.h"
#include "pt/pt_mechanics.h"
#include "pt/pt_ode.h"
#include "pt/pt_def.h"
#include "pt/pt_fastsim_def.h"
#include "pt/pt_vehicle.h"
#include "pt/pt_fastsim.h"
#include "pt/pt_io.h"
#include "pt/pt_plot.h"
#include "pt/pt_engine.h"
#include "pt/pt_perf.h"
#include "pt/pt_electric.h"
#include "pt/pt_consumption.h"
#include "pt/pt_hybrid.h"
#include "pt/pt_gears.h"
#include "pt/pt_gearset_io.h"
#include "pt/pt_clutch.h"

#endif
