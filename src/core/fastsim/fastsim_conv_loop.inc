/* fastsim_conv_loop.inc - the conventional vehicle's time loop of fastsim_run.c, included twice:
 * once with CONV_LOOP_UNIT_DT 1 (every step 1 s: the multiplications by dt and 1/dt vanish, exactly)
 * and once with 0 (any steps). The step's formulas are fastsim_step.h's, as in the reference path;
 * see fastsim_run.c for the model. Not a header: no include guard. */
static void CONV_LOOP_NAME(const pt_fastsim *m, const pt_series *cyc, pt_fastsim_recorder recorder, void *ctx,
                           run_sums *r)
{
    const int unit_dt = CONV_LOOP_UNIT_DT;
    const double aux = m->aux_in_kw;
    const double *t = cyc->time_s, *vc = cyc->speed_mps, *gr = cyc->grade;
    double v0 = vc[0], fc_prev = 0.0;
    double last_dt = -1.0, inv_dt = 0.0, last_grade = 0.0, sin_g = 0.0, cos_g = 1.0;
    double dist_m = 0.0, dist_mi = 0.0, cyc_dist_m = 0.0, fs_kwh = 0.0, fuel_kj = 0.0, drag_kj = 0.0, ascent_kj = 0.0,
           rr_kj = 0.0, brake_kj = 0.0, trans_kj = 0.0, aux_kj = 0.0, fc_kj = 0.0, tire_kj = 0.0, miss_max = 0.0;
    int miss_steps = 0;
    for (int i = 1; i < cyc->n; i++) {
        /* unit_dt: every step is 1 s, so x * dt and x * (1/dt) are x itself (exactly) */
        double dt = unit_dt ? 1.0 : t[i] - t[i - 1];
        if (unit_dt) {
            inv_dt = 1.0;
        } else if (dt != last_dt) {
            last_dt = dt;
            inv_dt = 1.0 / dt;
        }
        if (gr[i] != last_grade) {
            double th = atan(gr[i]);
            sin_g = sin(th);
            cos_g = cos(th);
            last_grade = gr[i];
        }
        double vt = vc[i];
        double cur_max_fc = fs_fc_limit_kw(m, fc_prev, dt);
        double cur_max_trans = fs_trans_limit_kw(m, 0.0, cur_max_fc, aux, v0, dt);
        conv_power c = conv_power_at(m, v0, vt, inv_dt, sin_g, cos_g, cur_max_trans);
        double v = vt;
        int iters = 0;
        if (!c.met) {
            v = newton_speed(m, v0, dt, sin_g, cos_g, cur_max_trans, &iters);
            c = conv_power_at(m, v0, v, inv_dt, sin_g, cos_g, cur_max_trans);
            miss_steps++;
        }
        double fc_out = fs_fc_out_kw(cur_max_fc, c.trans_in, 0.0, aux), fc_in = fs_fc_in_kw(m, fc_out);
        double dm = v * dt;
        dist_m += dm;
        dist_mi += dm * (1.0 / PT_FASTSIM_M_PER_MILE);
        cyc_dist_m += vt * dt;
        fs_kwh += fc_in * dt * (1.0 / 3.6e3);
        fuel_kj += fc_in * dt;
        drag_kj += c.road.drag * dt;
        ascent_kj += c.road.ascent * dt;
        rr_kj += c.road.rr * dt;
        tire_kj += c.road.tire * dt;
        brake_kj += c.fric * dt;
        trans_kj += (c.trans_in - c.trans_out) * dt;
        aux_kj += aux * dt;
        fc_kj += (fc_in - fc_out) * dt;
        double miss = fabs(v - vt);
        if (miss > miss_max) miss_max = miss;
        if (recorder) {
            pt_fastsim_step st;
            memset(&st, 0, sizeof st);
            st.index = i;
            st.time_s = t[i];
            st.dt_s = dt;
            st.speed_target_mps = vt;
            st.speed_mps = v;
            st.trace_met = iters == 0;
            st.drag_w = c.road.drag * 1000.0;
            st.accel_w = c.road.accel * 1000.0;
            st.ascent_w = c.road.ascent * 1000.0;
            st.rolling_w = c.road.rr * 1000.0;
            st.wheel_inertia_w = c.road.tire * 1000.0;
            st.wheel_w = c.road.whl * 1000.0;
            st.friction_brake_w = c.fric * 1000.0;
            st.trans_out_w = c.trans_out * 1000.0;
            st.trans_in_w = c.trans_in * 1000.0;
            st.fc_max_out_w = cur_max_fc * 1000.0;
            st.trans_max_out_w = cur_max_trans * 1000.0;
            st.fc_out_w = fc_out * 1000.0;
            st.fc_in_w = fc_in * 1000.0;
            st.aux_w = aux * 1000.0;
            st.soc = (double)NAN;
            recorder(ctx, &st);
        }
        v0 = v;
        fc_prev = fc_out;
    }
    r->dist_m = dist_m;
    r->dist_mi = dist_mi;
    r->cyc_dist_m = cyc_dist_m;
    r->fs_kwh = fs_kwh;
    r->fuel_kj = fuel_kj;
    r->drag_kj = drag_kj;
    r->ascent_kj = ascent_kj;
    r->rr_kj = rr_kj;
    r->brake_kj = brake_kj;
    r->trans_kj = trans_kj;
    r->aux_kj = aux_kj;
    r->fc_kj = fc_kj;
    r->tire_kj = tire_kj;
    r->miss_max = miss_max;
    r->miss_steps = miss_steps;
    r->soc_end = 0.0;
    r->v_end = v0;
}

