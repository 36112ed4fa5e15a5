/*
 * wrist_rk4.c - a plain C reference of the pneumatic vibratory wrist ("pneumatic vibratory
 * wrist for robotic assembly"), integrated with the paper's fixed-step RK4.
 *
 * What it is: the paper's model of both axes (x, y), each a double-acting cylinder fed by
 * two 3-way solenoid valves that a PWM comparator switches (PI controller output against
 * a triangular carrier), written straight from the paper's equations, without any of the
 * Rust library's optimisations: eq. (8) with pow(), no precomputed tables, one plain
 * function per physical part, compiled with `cc -O2` and libm only.
 *
 * What it is for:
 *   1. the benchmark reference of `cargo run --release -p build-tools -- speed`
 *      (build-tools/src/speed.rs): whole-process wall time of a plain C program doing the
 *      paper's RK4 at 0.2 ms, against `wrist simulate` (RK4 and the event solver);
 *   2. a cross-check of the Rust RK4 path (tests/model/c_reference.rs): same model, same
 *      scheme, same step, same order of the discrete updates, so the two agree to
 *      rounding (the only deliberate arithmetic difference is eq. (8)'s subsonic shape:
 *      pow() here, a 1e-12 polynomial in the library).
 *
 * The case: the Fig. 7 rig with every optional effect off (default parameters of Table 1,
 * the table of Fig. 4 and the captions of Figs. 6/7, as in src/model/params.rs and
 * src/model/gas.rs), both references 0, no load.
 *
 * It mirrors, in the Rust crate `vibratory-wrist`:
 *   src/simulation.rs     simulate() (output grid) and Simulation::advance_rk4 (steps,
 *                         discrete updates at each grid point, settling after each step)
 *   src/solver/rk4.rs     step() and steps_for()
 *   src/model/wrist.rs    initial_state, update_discrete, settle_after_step
 *   src/model/axis/       mod.rs (initial state), rhs.rs (paper_rates), discrete.rs
 *   src/model/orifice.rs  eq. (8);        src/model/chamber.rs   eq. (7)
 *   src/model/piston.rs   eq. (9), stick/slip and end stops
 *   src/model/friction.rs Fig. 4;         src/model/pwm.rs       eqs. (2)-(3)
 *   src/model/valve.rs    tau_on/tau_off delays; src/model/controller.rs eq. (1)
 *   src/model/sensor.rs   (ideal sensor); src/model/gas.rs       air
 *
 * Usage:   wrist_rk4 DURATION OUTPUT_INTERVAL STEP > out.csv
 *          e.g. wrist_rk4 2 1e-3 0.2e-3
 * Output:  time,x.position,x.p1,x.p2,y.position,y.p1,y.p2 (SI: s, m, Pa absolute), one row
 *          per output interval including t = 0, every number printed with %.17g.
 */

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>

/* The paper's units in SI (src/model/units.rs). */
#define KGF 9.80665
#define KGF_PER_CM2 98066.5
#define CM 0.01
#define CM2 1e-4
#define CM3 1e-6

/* Air and supply (section 3, Table 1). R is not in the paper: dry air. */
static const double K_AIR = 1.4;       /* heat capacity ratio k */
static const double R_AIR = 287.05;    /* J/(kg K) */
static const double TS = 298.15;       /* stagnation temperature, K */
static const double PS = 6.0 * KGF_PER_CM2;   /* supply, absolute */
static const double PATM = 1.0 * KGF_PER_CM2; /* atmosphere */

/* Continuous state of one axis: the paper's five. */
enum { X, V, P1, P2, INTEGRAL, AXIS_STATES };
#define AXES 2
#define STATES (AXES * AXIS_STATES)
#define MAX_PENDING 8

/* Parameters of one axis (Table 1, Fig. 4 table, Figs. 6-7 captions). */
typedef struct {
    double mass, area, dead_volume, half_stroke, orifice_area, viscous;
    double coulomb, stiction, decay_rate, plateau_velocity;
    double tau_on, tau_off, amplitude, frequency;
    double kp, ki, tau_i, sensor_gain, p1_initial, p2_initial;
} Axis;

/* A solenoid valve: spool position, last command, spool movements under way. */
typedef struct { double time; bool open; } Transition;
typedef struct {
    bool open, command;
    Transition pending[MAX_PENDING];
    int len;
} Valve;

typedef struct {
    bool s1;      /* comparator output: valve 1 commanded on */
    Valve valve1, valve2;
    bool stuck;   /* stick mode (static friction or an end stop) */
} Discrete;

static Axis axes[AXES];
/* Constants of eq. (8). */
static double subsonic, choked, critical_ratio;

/* Inputs of the Fig. 7 case: references 0, no load. */
static const double REFERENCE = 0.0, LOAD = 0.0;

static Axis make_axis(double mass, double coulomb_kgf, double stiction_kgf,
                      double orifice_cm2, double frequency, double viscous_kgf_s_per_cm)
{
    Axis a;
    a.mass = mass;
    a.area = 1.131 * CM2;
    a.dead_volume = 1.806 * CM3;
    a.half_stroke = 0.5 * 0.010; /* FESTO ADV-12-10: 10 mm stroke */
    a.orifice_area = orifice_cm2 * CM2;
    a.viscous = viscous_kgf_s_per_cm * KGF / CM;
    a.coulomb = coulomb_kgf * KGF;
    a.stiction = stiction_kgf * KGF;
    a.decay_rate = 3.5 / CM;
    a.plateau_velocity = 0.54 * CM;
    a.tau_on = 0.005;
    a.tau_off = 0.010;
    a.amplitude = 10.0;
    a.frequency = frequency;
    a.kp = 1.54;
    a.ki = 0.0;
    a.tau_i = 0.25;
    a.sensor_gain = 10.0 / CM; /* 10 V/cm, not in the paper */
    a.p1_initial = 0.5 * (PS + PATM);
    a.p2_initial = 0.5 * (PS + PATM);
    return a;
}

/* ---- eq. (8): mass flow through an orifice ---------------------------------------- */

/* (Pd/Pu)^(1/k) sqrt(1 - (Pd/Pu)^((k-1)/k)) */
static double subsonic_shape(double r)
{
    return pow(r, 1.0 / K_AIR) * sqrt(1.0 - pow(r, (K_AIR - 1.0) / K_AIR));
}

static double forward_flow(double ae, double pu, double pd)
{
    if (pu <= 0.0)
        return 0.0;
    double r = pd / pu;
    double c = r < critical_ratio ? choked : subsonic * subsonic_shape(r);
    return c * ae * pu / sqrt(TS);
}

/* Mass flow from a to b, negative when b is higher (back-flow). */
static double mass_flow(double ae, double pa, double pb)
{
    if (pa >= pb)
        return forward_flow(ae, pa, pb);
    return -forward_flow(ae, pb, pa);
}

/* ---- eqs. (1)-(3): PI controller, carrier, comparator ----------------------------- */

static double carrier(const Axis *a, double t)
{
    double periods = t * a->frequency;
    double phase = periods - floor(periods); /* t - n Tc, in periods */
    double slope = 4.0 * a->amplitude;
    if (phase < 0.25)
        return slope * phase;
    if (phase < 0.75)
        return a->amplitude - slope * (phase - 0.25);
    return slope * (phase - 0.75) - a->amplitude;
}

static double control(const Axis *a, const double *y)
{
    return a->kp * a->sensor_gain * (REFERENCE - y[X]) + a->ki / a->tau_i * y[INTEGRAL];
}

/* ---- eq. (9) and Fig. 4: piston and friction --------------------------------------- */

static double drive(const Axis *a, const double *y)
{
    return (y[P1] - y[P2]) * a->area + LOAD;
}

static double breakaway(const Axis *a) { return a->coulomb + a->stiction; }

static double sign(double x) { return copysign(1.0, x); }

static double sliding_friction(const Axis *a, double v, double f_drive)
{
    double speed = fabs(v);
    double magnitude = speed <= a->plateau_velocity
        ? breakaway(a)
        : a->coulomb + a->stiction * exp(-a->decay_rate * (speed - a->plateau_velocity));
    return (v != 0.0 ? sign(v) : sign(f_drive)) * magnitude;
}

/* ---- right-hand side of one axis, discrete state held ------------------------------ */

static void axis_derivatives(const Axis *a, const double *y, const Discrete *d, double *dy)
{
    double f = drive(a, y);
    double v = d->stuck ? 0.0 : y[V];
    double acceleration = d->stuck
        ? 0.0
        : (f - a->viscous * y[V] - sliding_friction(a, y[V], f)) / a->mass;
    /* valve on: chamber to the supply; off: to the atmosphere (eq. 8) */
    double m1 = mass_flow(a->orifice_area, d->valve1.open ? PS : PATM, y[P1]);
    double m2 = mass_flow(a->orifice_area, d->valve2.open ? PS : PATM, y[P2]);
    /* eq. (7): chambers V0 + A x and V0 - A x */
    double v1 = a->dead_volume + a->area * y[X];
    double v2 = a->dead_volume - a->area * y[X];
    double k_r_ts = K_AIR * R_AIR * TS;
    dy[X] = v;
    dy[V] = acceleration;
    dy[P1] = (k_r_ts * m1 - K_AIR * y[P1] * (a->area * v)) / v1;
    dy[P2] = (k_r_ts * m2 - K_AIR * y[P2] * (-a->area * v)) / v2;
    dy[INTEGRAL] = a->sensor_gain * (REFERENCE - y[X]);
}

static void derivatives(const double *y, const Discrete *d, double *dy)
{
    for (int i = 0; i < AXES; i++)
        axis_derivatives(&axes[i], y + i * AXIS_STATES, &d[i], dy + i * AXIS_STATES);
}

/* Classical RK4 over h, discrete state held. */
static void rk4_step(double *y, const Discrete *d, double h)
{
    double k1[STATES], k2[STATES], k3[STATES], k4[STATES], stage[STATES];
    derivatives(y, d, k1);
    for (int i = 0; i < STATES; i++)
        stage[i] = y[i] + 0.5 * h * k1[i];
    derivatives(stage, d, k2);
    for (int i = 0; i < STATES; i++)
        stage[i] = y[i] + 0.5 * h * k2[i];
    derivatives(stage, d, k3);
    for (int i = 0; i < STATES; i++)
        stage[i] = y[i] + h * k3[i];
    derivatives(stage, d, k4);
    for (int i = 0; i < STATES; i++)
        y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

/* ---- solenoid valves with delays (Fig. 3) ------------------------------------------ */

static bool valve_final_state(const Valve *v)
{
    return v->len > 0 ? v->pending[v->len - 1].open : v->open;
}

/* The command changes at t: the spool follows tau_on / tau_off later; a movement that
 * would come after this one is cancelled (a short off pulse is swallowed). */
static void valve_command(Valve *v, double t, bool on, const Axis *a)
{
    if (on == v->command)
        return;
    v->command = on;
    double time = t + (on ? a->tau_on : a->tau_off);
    while (v->len > 0 && v->pending[v->len - 1].time > time)
        v->len--;
    if (valve_final_state(v) == on)
        return;
    if (v->len == MAX_PENDING) {
        v->len--;
        return;
    }
    v->pending[v->len].time = time;
    v->pending[v->len].open = on;
    v->len++;
}

/* Applies the spool movements due at or before t. */
static void valve_advance(Valve *v, double t)
{
    int due = 0;
    while (due < v->len && v->pending[due].time <= t)
        due++;
    if (due == 0)
        return;
    v->open = v->pending[due - 1].open;
    for (int i = due; i < v->len; i++)
        v->pending[i - due] = v->pending[i];
    v->len -= due;
}

/* ---- discrete updates ---------------------------------------------------------------- */

/* At a grid point: spools due move, a stuck piston driven hard enough breaks loose, the
 * comparator is sampled and commands the valves. */
static void update_discrete(double t, const double *y_all, Discrete *d_all)
{
    for (int i = 0; i < AXES; i++) {
        const Axis *a = &axes[i];
        const double *y = y_all + i * AXIS_STATES;
        Discrete *d = &d_all[i];
        valve_advance(&d->valve1, t);
        valve_advance(&d->valve2, t);
        if (d->stuck) {
            double f = drive(a, y);
            bool pressed_into_stop = (y[X] >= a->half_stroke && f > 0.0)
                                     || (y[X] <= -a->half_stroke && f < 0.0);
            if (fabs(f) > breakaway(a) && !pressed_into_stop)
                d->stuck = false;
        }
        bool s1 = control(a, y) >= carrier(a, t);
        if (s1 != d->s1) {
            d->s1 = s1;
            valve_command(&d->valve1, t, s1, a);
            valve_command(&d->valve2, t, !s1, a);
        }
    }
}

/* After a step: an end stop reached is an inelastic impact; a velocity that passed through
 * zero under a force static friction can hold sticks. */
static void settle_after_step(const double *y_before, double *y_all, Discrete *d_all)
{
    for (int i = 0; i < AXES; i++) {
        const Axis *a = &axes[i];
        double *y = y_all + i * AXIS_STATES;
        Discrete *d = &d_all[i];
        if (d->stuck)
            continue;
        if (fabs(y[X]) >= a->half_stroke) {
            y[X] = fmin(fmax(y[X], -a->half_stroke), a->half_stroke);
            y[V] = 0.0;
            d->stuck = true;
        } else if (y_before[i * AXIS_STATES + V] * y[V] <= 0.0
                   && fabs(drive(a, y)) <= breakaway(a)) {
            y[V] = 0.0;
            d->stuck = true;
        }
    }
}

/* At rest at the reference, chambers at their initial pressures, valves settled where
 * the comparator puts them at t0, stuck if static friction holds the drive. */
static void initial_state(double t0, double *y_all, Discrete *d_all)
{
    for (int i = 0; i < AXES; i++) {
        const Axis *a = &axes[i];
        double *y = y_all + i * AXIS_STATES;
        Discrete *d = &d_all[i];
        y[X] = fmin(fmax(REFERENCE, -a->half_stroke), a->half_stroke);
        y[V] = 0.0;
        y[P1] = a->p1_initial;
        y[P2] = a->p2_initial;
        y[INTEGRAL] = 0.0;
        d->s1 = control(a, y) >= carrier(a, t0);
        d->valve1 = (Valve){ .open = d->s1, .command = d->s1, .len = 0 };
        d->valve2 = (Valve){ .open = !d->s1, .command = !d->s1, .len = 0 };
        d->stuck = fabs(drive(a, y)) <= breakaway(a);
    }
}

/* Number of equal steps no longer than h_max that cover span. */
static long steps_for(double span, double h_max)
{
    double n = ceil((span / h_max) * (1.0 - 1e-12));
    return n < 1.0 ? 1 : (long)n;
}

static void print_row(double t, const double *y)
{
    printf("%.17g", t);
    for (int i = 0; i < AXES; i++) {
        const double *ya = y + i * AXIS_STATES;
        printf(",%.17g,%.17g,%.17g", ya[X], ya[P1], ya[P2]);
    }
    printf("\n");
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: %s DURATION OUTPUT_INTERVAL STEP > out.csv\n", argv[0]);
        return 2;
    }
    double duration = atof(argv[1]), interval = atof(argv[2]), step = atof(argv[3]);
    if (!(duration > 0.0 && interval > 0.0 && step > 0.0)) {
        fprintf(stderr, "%s: DURATION, OUTPUT_INTERVAL and STEP must be positive\n", argv[0]);
        return 2;
    }
    /* x: 2.15 kg gripper, 14 Hz; y: 1.7 kg, 16 Hz (Fig. 7). */
    axes[0] = make_axis(2.15, 0.37, 0.27, 5.089e-4, 14.0, 0.075);
    axes[1] = make_axis(1.7, 0.79, 0.42, 8.461e-4, 16.0, 0.085);
    subsonic = sqrt(2.0 * K_AIR / (R_AIR * (K_AIR - 1.0)));
    critical_ratio = pow(2.0 / (K_AIR + 1.0), K_AIR / (K_AIR - 1.0));
    choked = subsonic * subsonic_shape(critical_ratio);

    double y[STATES], y_before[STATES];
    Discrete d[AXES];
    double time = 0.0;
    initial_state(time, y, d);
    printf("time,x.position,x.p1,x.p2,y.position,y.p1,y.p2\n");
    print_row(time, y);

    /* Output rows at duration k / samples; between two rows, equal RK4 steps no longer
     * than STEP ending exactly on the row (as simulation::simulate and advance_rk4). */
    long samples = steps_for(duration, interval);
    for (long k = 1; k <= samples; k++) {
        double t_end = duration * k / samples;
        double span = t_end - time;
        long n = steps_for(span, step);
        double h = span / n;
        for (long j = 0; j < n; j++) {
            double t = time + j * h;
            update_discrete(t, y, d);
            for (int i = 0; i < STATES; i++)
                y_before[i] = y[i];
            rk4_step(y, d, h);
            settle_after_step(y_before, y, d);
        }
        for (int i = 0; i < STATES; i++) {
            if (!isfinite(y[i])) {
                fprintf(stderr, "%s: the state left the model's domain by t = %g s\n",
                        argv[0], t_end);
                return 1;
            }
        }
        time = t_end;
        print_row(time, y);
    }
    return 0;
}
