/* fastsim_bev_lean.inc - the battery-electric vehicle's time loop for the common case (every step
 * 1 s, no recorder), included once by fastsim_run.c. Not a header: no include guard.
 *
 * The step's formulas are fastsim_step.h's, the reference path's (set_limits, set_power,
 * set_electric for a vehicle without an engine) with dt = 1, so the same bits
 * (tests/unit/test_fastsim_model.c compares them exactly). What differs is where the work is
 * done. Each block of BEV_BLOCK steps goes through three passes:
 *  1. lean_prepass: every step at the target speeds, as if the previous target had been met
 *     (v0 = v*_{i-1}): the road load, the regen share max_regen/(1 + a exp(-b (mph_mean + 1)))
 *     below the acceptance, the friction brake, the driveline power, the motor's electrical power
 *     by the floor look-up and the battery's energy and loss of the step. Nothing here depends on
 *     the state, so the steps overlap in the processor, and exp's call (every xmm register is
 *     call-clobbered) stays out of the time loop;
 *  2. the time loop: the SOC-dependent limits (set_misc_calcs, set_comp_lims) and the tests that
 *     make the pass's step the real one: the previous speed is the previous target to the bit,
 *     the trace is met (P_req <= P_trans,max), no high-acceleration help takes the accessories
 *     off the battery, and, braking, the regen is below the acceptance and -P_trans,in below the
 *     motor's regen limit (then FASTSim's min/max rules give exactly the pass's values), or,
 *     driving, the all-electric conditions hold. Then the state update is one subtraction (the
 *     battery energy); otherwise lean_full_step runs every rule at the achieved speed (trace
 *     misses with the Newton solve, capped regen, the hybrid rules) and overwrites the step's
 *     terms;
 *  3. the sums in step order from the per-step terms (adding a zero term changes no sum: the
 *     sums start at +0 and cannot become -0).
 * The 1-s check of the steps is part of pass 1: at the first step that is not 1 s the function
 * returns 0 and the caller runs the general loop from the start. */
#define BEV_BLOCK 128

#if defined(__GNUC__)
#define FS_NOINLINE __attribute__((noinline))
#else
#define FS_NOINLINE
#endif

/* out-of-line calls of the step's functions: what the time loop rarely needs (exp, the motor
 * look-ups, the Newton solve) stays out of its registers */
static FS_NOINLINE double regen_perc_slow(const pt_fastsim *m, double mph, double v0) { return fs_regen_perc(m, mph, v0); }

static FS_NOINLINE double lean_lim_in(const pt_fastsim *m, double cur_elec) { return fs_mc_elec_in_limit_kw(m, cur_elec); }

static FS_NOINLINE double lean_cmmi(const pt_fastsim *m, double cur_chg) { return fs_regen_acceptance_kw(m, cur_chg); }

/* sin and cos of atan(grade) */
static FS_NOINLINE void lean_grade(double grade, double *sin_g, double *cos_g)
{
    double th = atan(grade);
    *sin_g = sin(th);
    *cos_g = cos(th);
}

/* the achieved speed of a missed step (dt = 1) */
static FS_NOINLINE double lean_newton(const pt_fastsim *m, double v0, double sin_g, double cos_g, double cmt)
{
    int iters = 0;
    return newton_speed(m, v0, 1.0, sin_g, cos_g, cmt, &iters);
}

/* the motor power when the step cannot run all-electric (the rare branch of the BEV loop) */
typedef struct lean_rare {
    double soc0, vt, cur_ess_max, cur_chg, cur_elec, lim_in, cmmo, trans_out, trans_in, cmmi, accel_buff_soc;
    int met;
} lean_rare;

static FS_NOINLINE double lean_rare_mc(const pt_fastsim *m, const lean_rare *q)
{
    step_vals s;
    prev_state p;
    memset(&s, 0, sizeof s);
    memset(&p, 0, sizeof p);
    p.soc = q->soc0;
    s.dt = 1.0;
    s.inv_dt = 1.0;
    s.cyc_mps = q->vt;
    s.cyc_mph = q->vt * PT_FASTSIM_MPH_PER_MPS;
    s.aux_in = m->aux_in_kw;
    s.cur_ess_max_kw_out = q->cur_ess_max;
    s.cur_max_ess_chg_kw = q->cur_chg;
    s.cur_max_elec_kw = q->cur_elec;
    s.mc_elec_in_lim_kw = q->lim_in;
    s.cur_max_mc_kw_out = q->cmmo;
    s.cur_max_fc_kw_out = 0.0;
    s.trans_out = q->trans_out;
    s.trans_in = q->trans_in;
    double c = q->cmmi;
    double min_mc_2help_fc = q->met ? pmax(q->trans_in - 0.0, -c) : pmax(q->cmmo, -c);
    return pmax(min_mc_2help_fc, mc_if_fc_req(m, &p, &s, q->accel_buff_soc));
}

/* the state carried from step to step */
typedef struct bev_state {
    double v0, soc0, ess_kwh, mc_prev, miss_max;
    double memo_elec, memo_lim_in, memo_chg, memo_cmmi;
    int high_prev, miss_steps, v0_is_prev_target;
} bev_state;

/* one block of steps: what the pass before the time loop computes at the target speeds, and
 * each step's terms of the sums (a step the time loop recomputes overwrites its terms) */
typedef struct bev_block {
    double req[BEV_BLOCK], tin[BEV_BLOCK], tin_m[BEV_BLOCK], abs_soc[BEV_BLOCK], pw[BEV_BLOCK], d[BEV_BLOCK],
        mcm[BEV_BLOCK], sin_g[BEV_BLOCK], cos_g[BEV_BLOCK];
    double v[BEV_BLOCK], drag[BEV_BLOCK], ascent[BEV_BLOCK], rr[BEV_BLOCK], tire[BEV_BLOCK], fric[BEV_BLOCK],
        regen[BEV_BLOCK], trans[BEV_BLOCK], mc[BEV_BLOCK], el[BEV_BLOCK];
    unsigned char kind[BEV_BLOCK];
} bev_block;

enum { KIND_FULL = 0, KIND_TRACTION = 1, KIND_BRAKE = 2, KIND_IDLE = 3 };

static inline double lean_cmmi_memo(const pt_fastsim *m, bev_state *st, double cur_chg)
{
    if (cur_chg != st->memo_chg) {
        st->memo_cmmi = lean_cmmi(m, cur_chg);
        st->memo_chg = cur_chg;
    }
    return st->memo_cmmi;
}

/* one full step (every rule, any previous speed), for the steps the fast test refuses */
static FS_NOINLINE void lean_full_step(const pt_fastsim *m, bev_state *st, bev_block *b, int k, double vt, int high,
                                       double cur_ess_max, double cur_chg, double cur_elec, double lim_in, double cmmo,
                                       double cmt)
{
    const double te = m->trans_eff;
    const double v0 = st->v0;
    double v = vt, regen, fric, trans_out;
    fs_road r;
    int met;
    for (int pass = 0;; pass++) {
        r = fs_road_load(m, v0, v, 1.0, fs_ascent_n(m, b->sin_g[k]), fs_rolling_n(m, b->cos_g[k]));
        const double whl = r.whl;
        double req = whl;
        regen = 0.0;
        fric = 0.0;
        if (whl < 0.0) {
            /* with no braking demand fric = -0 and req = whl exactly; here the full rule */
            const double regen_cap = lean_cmmi_memo(m, st, cur_chg) * te;
            if (regen_cap != 0.0) regen = fs_regen_kw(regen_cap, regen_perc_slow(m, vt * PT_FASTSIM_MPH_PER_MPS, v0), whl);
            fric = fs_fric_kw(regen, whl);
            req = whl + fric;
        }
        met = req <= cmt;
        trans_out = met ? req : cmt;
        if (met || pass == 1) break;
        v = lean_newton(m, v0, b->sin_g[k], b->cos_g[k], cmt);
        st->miss_steps++;
    }
    const double trans_in = fs_trans_in_kw(m, trans_out);

    /* motor, battery, SOC (set_hybrid_cont_calcs .. set_hybrid_cont_decisions for no engine) */
    double mc_mech;
    if (trans_in <= 0.0) {
        mc_mech = fs_mc_regen_mech_kw(lean_cmmi_memo(m, st, cur_chg), trans_in);
    } else {
        const double accel_buff_soc = fs_accel_buff_soc(m, vt);
        if (accel_buff_soc < st->soc0 && (trans_in - 1e-6) <= cmmo) {
            mc_mech = trans_in;
        } else {
            lean_rare q;
            q.soc0 = st->soc0;
            q.vt = vt;
            q.cur_ess_max = cur_ess_max;
            q.cur_chg = cur_chg;
            q.cur_elec = cur_elec;
            q.lim_in = lim_in;
            q.cmmo = cmmo;
            q.trans_out = trans_out;
            q.trans_in = trans_in;
            q.cmmi = lean_cmmi_memo(m, st, cur_chg);
            q.accel_buff_soc = accel_buff_soc;
            q.met = met;
            mc_mech = lean_rare_mc(m, &q);
        }
    }
    const double mc_elec = fs_mc_elec_kw(m, mc_mech);
    const double ess_out = fs_ess_out_kw(m, mc_elec, high || m->no_elec_aux);
    double el;
    st->ess_kwh = st->ess_kwh - fs_ess_kwh_used(m, ess_out, 1.0, &el);

    b->v[k] = v;
    b->drag[k] = r.drag;
    b->ascent[k] = r.ascent;
    b->rr[k] = r.rr;
    b->tire[k] = r.tire;
    b->fric[k] = fric;
    b->regen[k] = regen;
    b->trans[k] = trans_in - trans_out;
    b->mc[k] = mc_elec - mc_mech;
    b->el[k] = el;
    if (v != vt) {
        const double miss = fabs(v - vt);
        if (miss > st->miss_max) st->miss_max = miss;
    }
    /* the next step may use the pass's values only if this speed is the target, to the bit */
    st->v0_is_prev_target = memcmp(&v, &vt, sizeof v) == 0;
    st->v0 = v;
    st->soc0 = st->ess_kwh * m->inv_kwh;
    st->mc_prev = mc_mech;
    st->high_prev = high;
}

/* the pass before the time loop: every step of the block at the target speeds, the previous
 * speed being the previous target (what a met trace gives), with the tests the time loop must
 * make before using the results (kind) */
static int lean_prepass(const pt_fastsim *restrict m, const double *restrict t, const double *restrict vc,
                        const double *restrict gr, int i0, int i1, bev_block *restrict b, double *last_grade,
                        double *sin_g, double *cos_g)
{
    int unit = 1;
    const int aux_on_fc = m->no_elec_aux;
    double lg = *last_grade, sg = *sin_g, cg = *cos_g;
    double f_ascent = fs_ascent_n(m, sg), f_rolling = fs_rolling_n(m, cg);
    for (int i = i0; i < i1; i++) {
        const int k = i - i0;
        unit &= t[i] - t[i - 1] == 1.0;
        if (gr[i] != lg) {
            lean_grade(gr[i], &sg, &cg);
            f_ascent = fs_ascent_n(m, sg);
            f_rolling = fs_rolling_n(m, cg);
            lg = gr[i];
        }
        b->sin_g[k] = sg;
        b->cos_g[k] = cg;
        const double vp = vc[i - 1], vt = vc[i];
        const fs_road r = fs_road_load(m, vp, vt, 1.0, f_ascent, f_rolling);
        const double whl = r.whl;
        double req, fric = 0.0, regen = 0.0;
        int kind;
        if (whl < 0.0) {
            /* braking: the regen share below the acceptance (tested in the loop: then
             * fs_regen_kw's min with the acceptance is the share), and the motor takes trans_in
             * when -trans_in is below the acceptance (tested in the loop) */
            const double pw = fs_regen_perc(m, vt * PT_FASTSIM_MPH_PER_MPS, vp) * -whl;
            b->pw[k] = pw;
            regen = pmax(pw, 0.0);
            fric = fs_fric_kw(regen, whl);
            req = whl + fric;
        } else {
            req = whl;
        }
        const double tin = fs_trans_in_kw(m, req);
        if (whl < 0.0) {
            kind = tin <= 0.0 ? KIND_BRAKE : KIND_FULL;
        } else if (tin <= 0.0) {
            /* standing still: the motor power is a zero whatever the acceptance */
            kind = KIND_IDLE;
        } else {
            kind = KIND_TRACTION;
            b->abs_soc[k] = fs_accel_buff_soc(m, vt);
            b->tin_m[k] = tin - 1e-6;
        }
        /* the motor takes the driveline's input in every kind the loop may accept */
        const double mcm = tin, mce = fs_mc_elec_kw(m, tin);
        const double ess_out = fs_ess_out_kw(m, mce, aux_on_fc);
        double el;
        b->d[k] = fs_ess_kwh_used(m, ess_out, 1.0, &el);
        b->kind[k] = (unsigned char)kind;
        b->req[k] = req;
        b->tin[k] = tin;
        b->mcm[k] = mcm;
        b->v[k] = vt;
        b->drag[k] = r.drag;
        b->ascent[k] = r.ascent;
        b->rr[k] = r.rr;
        b->tire[k] = r.tire;
        b->fric[k] = fric;
        b->regen[k] = regen;
        b->trans[k] = tin - req;
        b->mc[k] = mce - mcm;
        b->el[k] = el;
    }
    *last_grade = lg;
    *sin_g = sg;
    *cos_g = cg;
    return unit;
}

/* returns 0, with *r unspecified, as soon as it finds a step that is not 1 s long */
static int run_bev_lean(const pt_fastsim *restrict m, const pt_series *cyc, double init_soc, run_sums *restrict r)
{
    const double te = m->trans_eff, aux = m->aux_in_kw;
    const int aux_on_fc = m->no_elec_aux;
    const double *restrict vc = cyc->speed_mps, *restrict gr = cyc->grade;
    const int n = cyc->n;
    bev_state st;
    st.v0 = vc[0];
    st.soc0 = init_soc;
    st.ess_kwh = init_soc * m->ess_max_kwh;
    st.mc_prev = 0.0;
    st.miss_max = 0.0;
    /* memo of two look-ups whose inputs repeat from step to step (exact: same input, same output) */
    st.memo_elec = NAN;
    st.memo_lim_in = 0.0;
    st.memo_chg = NAN;
    st.memo_cmmi = 0.0;
    st.high_prev = 0;
    st.miss_steps = 0;
    st.v0_is_prev_target = 1;
    double last_grade = 0.0, sin_g = 0.0, cos_g = 1.0;
    double dist_m = 0.0, dist_mi = 0.0, cyc_dist_m = 0.0, drag_kj = 0.0, ascent_kj = 0.0, rr_kj = 0.0, brake_kj = 0.0,
           trans_kj = 0.0, mc_kj = 0.0, ess_loss_kj = 0.0, aux_kj = 0.0, tire_kj = 0.0, regen_kj = 0.0;
    bev_block b;
    for (int i0 = 1; i0 < n; i0 += BEV_BLOCK) {
        const int i1 = n - i0 > BEV_BLOCK ? i0 + BEV_BLOCK : n;
        if (!lean_prepass(m, cyc->time_s, vc, gr, i0, i1, &b, &last_grade, &sin_g, &cos_g)) return 0;

        double v0 = st.v0, soc0 = st.soc0, ess_kwh = st.ess_kwh, mc_prev = st.mc_prev;
        int high_prev = st.high_prev, v0_ok = st.v0_is_prev_target;
        for (int i = i0; i < i1; i++) {
            const int k = i - i0;
            /* limits (set_misc_calcs, set_comp_lims) */
            const int high = fs_high_acc_fc_on(m, soc0, high_prev);
            const double cur_ess_max = fs_ess_discharge_limit_kw(m, soc0, 1.0);
            const double cur_elec = cur_ess_max - aux;
            if (cur_elec != st.memo_elec) {
                st.memo_lim_in = lean_lim_in(m, cur_elec);
                st.memo_elec = cur_elec;
            }
            const double lim_in = st.memo_lim_in;
            const double cmmo = fs_mc_out_limit_kw(m, lim_in, mc_prev, 1.0);
            const double x = (aux_on_fc || high) ? aux : pmin(cur_elec, 0.0);
            const double cmt = fs_trans_limit_kw(m, cmmo, 0.0, x, v0, 1.0);

            /* the pass's step is this step when the previous speed was the target, the trace is
             * met, the SOC needs no high-acceleration help (it drops the accessories from the
             * battery) and the branch conditions the pass could not know hold */
            const int kind = b.kind[k];
            int fast = v0_ok && kind != KIND_FULL && !(high && !aux_on_fc) && b.req[k] <= cmt;
            if (fast) {
                if (kind == KIND_TRACTION) {
                    fast = b.abs_soc[k] < soc0 && b.tin_m[k] <= cmmo;
                } else if (kind == KIND_BRAKE) {
                    const double c = lean_cmmi_memo(m, &st, fs_ess_charge_limit_kw(m, soc0, 1.0));
                    fast = b.pw[k] < c * te && -b.tin[k] < c;
                }
            }
            if (fast) {
                ess_kwh = ess_kwh - b.d[k];
                mc_prev = b.mcm[k];
                v0 = vc[i];
                soc0 = ess_kwh * m->inv_kwh;
                high_prev = high;
            } else {
                st.v0 = v0;
                st.soc0 = soc0;
                st.ess_kwh = ess_kwh;
                st.mc_prev = mc_prev;
                st.high_prev = high_prev;
                lean_full_step(m, &st, &b, k, vc[i], high, cur_ess_max, fs_ess_charge_limit_kw(m, soc0, 1.0), cur_elec,
                               lim_in, cmmo, cmt);
                v0 = st.v0;
                soc0 = st.soc0;
                ess_kwh = st.ess_kwh;
                mc_prev = st.mc_prev;
                high_prev = st.high_prev;
                v0_ok = st.v0_is_prev_target;
                continue;
            }
            v0_ok = 1;
        }
        st.v0 = v0;
        st.soc0 = soc0;
        st.ess_kwh = ess_kwh;
        st.mc_prev = mc_prev;
        st.high_prev = high_prev;
        st.v0_is_prev_target = v0_ok;

        /* sums (set_post_scalars), dt = 1, in step order */
        for (int i = i0; i < i1; i++) {
            const int k = i - i0;
            dist_m += b.v[k];
            dist_mi += b.v[k] * (1.0 / PT_FASTSIM_M_PER_MILE);
            cyc_dist_m += vc[i];
            drag_kj += b.drag[k];
            ascent_kj += b.ascent[k];
            rr_kj += b.rr[k];
            tire_kj += b.tire[k];
            brake_kj += b.fric[k];
            regen_kj += b.regen[k];
            trans_kj += b.trans[k];
            mc_kj += b.mc[k];
            ess_loss_kj += b.el[k];
            aux_kj += aux;
        }
    }
    r->dist_m = dist_m;
    r->dist_mi = dist_mi;
    r->cyc_dist_m = cyc_dist_m;
    r->drag_kj = drag_kj;
    r->ascent_kj = ascent_kj;
    r->rr_kj = rr_kj;
    r->brake_kj = brake_kj;
    r->regen_kj = regen_kj;
    r->trans_kj = trans_kj;
    r->mc_kj = mc_kj;
    r->ess_loss_kj = ess_loss_kj;
    r->aux_kj = aux_kj;
    r->tire_kj = tire_kj;
    r->miss_max = st.miss_max;
    r->miss_steps = st.miss_steps;
    r->soc_end = st.soc0;
    r->v_end = st.v0;
    return 1;
}
#undef BEV_BLOCK
#undef FS_NOINLINE
