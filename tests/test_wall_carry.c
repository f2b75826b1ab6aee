/* A sphere at rest at the bottom of the turning drum (SPEC §2 wall: velocity Omega x r_c) is
 * dragged by friction: the slip Omega R - (R-r) phi' - r w_x falls at 7/2 mu g until it rolls, then
 * 7/5 (R-r) phi'' = -g sin(phi) (period 2 pi sqrt(7 (R-r) / 5 g)) with w_x = Omega R / r on
 * average. With mu = 0.01 it cannot be carried: it slides about phi* = atan(mu) while r w_x grows
 * at 5/2 mu g. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "check.h"
#include "tumble/engine/sim.h"

#define PI 3.14159265358979323846

typedef struct carry_sim {
  tb_sim s;
  double r, m, omega, R;
} carry_sim;

/* Paper drum (R = 0.1 m, 0.5 rev/s, g = 9.81), one small grain resting at the bottom at its static
 * overlap m g / k, at rest in the lab frame. A 5 cm long drum keeps the cell grid small. */
static int carry_init(carry_sim *c, double mu) {
  tb_profile prof;
  tb_params_defaults(&prof);
  prof.p.drum_length = 0.05;
  prof.p.mu = mu;
  const int present[TB_NSPECIES] = {1, 0};
  tb_err err;
  tb_err_clear(&err);
  if (tb_sim_init_custom(&c->s, &prof.p, 1, present, &err)) {
    fprintf(stderr, "init: %s\n", err.msg);
    return -1;
  }
  c->r = c->s.model.radius[TB_SMALL], c->m = c->s.model.mass[TB_SMALL];
  c->omega = c->s.drum.omega, c->R = c->s.drum.R;
  const double z0 = -c->R + c->r - c->m * prof.p.gravity / c->s.model.wall[TB_SMALL].k;
  tb_sim_set_grain(&c->s, 0, TB_SMALL, 0, 0, z0, 0, 0, 0);
  if (tb_sim_start(&c->s, &err)) {
    fprintf(stderr, "start: %s\n", err.msg);
    return -1;
  }
  return 0;
}

/* Angle of the centre from the bottom (positive towards +y, the way the wall moves there) and the
 * slip speed of the contact point against the wall. */
static void carry_state(const carry_sim *c, double *phi, double *slip) {
  const tb_grains *g = &c->s.g;
  const double y = g->y[0], z = g->z[0], rho = sqrt(y * y + z * z);
  *phi = atan2(y, -z);
  /* contact point: on the ray from the axis through the centre, at the wall */
  const double ux = 0, uy = y / rho, uz = z / rho;     /* outward unit vector */
  const double ax = 0, ay = c->r * uy, az = c->r * uz; /* centre -> contact point */
  const double vcx = g->vx[0] + (g->wy[0] * az - g->wz[0] * ay);
  const double vcy = g->vy[0] + (g->wz[0] * ax - g->wx[0] * az);
  const double vcz = g->vz[0] + (g->wx[0] * ay - g->wy[0] * ax);
  const double wx = 0, wy = -c->omega * c->R * uz, wz = c->omega * c->R * uy; /* Omega x r_c */
  double sx = vcx - wx, sy = vcy - wy, sz = vcz - wz;
  const double sn = sx * ux + sy * uy + sz * uz; /* drop the normal part */
  sx -= sn * ux, sy -= sn * uy, sz -= sn * uz;
  *slip = sqrt(sx * sx + sy * sy + sz * sz);
}

static void check_carried(void) {
  carry_sim c;
  if (carry_init(&c, 0.3)) {
    CHECK(0, "mu = 0.3: init failed");
    return;
  }
  const double g = 9.81, mu = 0.3, Rc = c.R - c.r, vw = c.omega * c.R;
  /* Coulomb phase: the slip speed falls at 7/2 mu g until the viscous branch g_t v_s of the
   * regularised law takes over at v_c = mu m g / g_t; it then decays as exp(-g_t t / m_t) to the
   * threshold 1e-3 Omega R used below. g_t is the viscosity of the stable treatment (it lengthens
   * the tail from m_t/gamma_t = 2 us to ~0.2 ms; the Coulomb phase is unchanged). */
  const tb_pair_law *wl = &c.s.model.wall[TB_SMALL];
  const double v_c = mu * c.s.model.mass[TB_SMALL] * g / wl->g_t;
  const double t_slip = (vw - v_c) / (3.5 * mu * g) + wl->m_t / wl->g_t * log(v_c / (1e-3 * vw));
  const double period = 2 * PI * sqrt(7 * Rc / (5 * g));
  /* rolling starts at (R-r) phi' = 2/7 Omega R; energy 7/10 m v^2 = m g (R-r)(1 - cos phi_max) */
  const double v1 = 2.0 / 7.0 * vw;
  const double phi_max = acos(1 - 0.7 * v1 * v1 / (g * Rc));
  /* after the slip phase phi rises to phi_max, crosses zero downwards at t_s + T/2, reaches
   * -phi_max, and crosses upwards at t_s + T: run to just past that */
  double t_roll = -1, phi, slip, phi_hi = -1, phi_lo = 1, slip_after = 0, wsum = 0;
  double t_down = -1, t_up = -1, phi_prev = 0;
  long nw = 0;
  tb_err err;
  tb_err_clear(&err);
  const long nsteps = (long)((t_slip + 1.1 * period) / c.s.dt);
  for (long k = 0; k < nsteps; k++) {
    if (tb_sim_run(&c.s, 1, &err)) {
      CHECK(0, "mu = 0.3: run failed: %s", err.msg);
      break;
    }
    const double t = tb_sim_time(&c.s);
    carry_state(&c, &phi, &slip);
    if (t_roll < 0 && slip < 1e-3 * vw) t_roll = t;
    if (t_roll > 0) {
      phi_hi = fmax(phi_hi, phi), phi_lo = fmin(phi_lo, phi);
      if (slip > slip_after) slip_after = slip;
      /* zero crossings, interpolated */
      if (t_down < 0 && phi_prev > 0 && phi <= 0) t_down = t - c.s.dt * phi / (phi - phi_prev);
      if (t_down > 0 && t_up < 0 && phi_prev < 0 && phi >= 0)
        t_up = t - c.s.dt * phi / (phi - phi_prev);
      /* between two zero crossings the mean of phi' is 0, so the mean of r w_x is Omega R */
      if (t_down > 0 && t_up < 0) wsum += c.s.g.wx[0], nw++;
    }
    phi_prev = phi;
  }
  const double w_mean = nw ? wsum / nw : 0, half = t_up - t_down;
  printf("mu = 0.3: slip ends at %.5f s (analytic %.5f, %+.2e); amplitude %.5f / %.5f rad "
         "(analytic %.5f, %+.2e); period %.5f s (analytic %.5f, %+.2e); mean w_x over a half "
         "period %.3f rad/s (Omega R / r = %.3f, %+.2e); largest slip when rolling %.3e m/s = "
         "%.2e Omega R\n",
         t_roll, t_slip, t_roll / t_slip - 1, phi_hi, phi_lo, phi_max, phi_hi / phi_max - 1,
         2 * half, period, 2 * half / period - 1, w_mean, vw / c.r, w_mean / (vw / c.r) - 1,
         slip_after, slip_after / vw);
  /* the slip rate 7/2 mu g ignores g sin(phi) (phi < 0.015 here): 0.3 % */
  CHECK_REL(t_roll, t_slip, 0.01, "mu = 0.3: end of the slip phase (Coulomb + viscous tail) (s)");
  CHECK(t_down > 0 && t_up > 0, "mu = 0.3: no full swing (zero crossings at %g, %g s)", t_down,
        t_up);
  CHECK_REL(2 * half, period, 0.01, "mu = 0.3: rolling period 2 pi sqrt(7 (R-r) / 5 g) (s)");
  /* the estimate ignores gravity during the slip phase (phi reaches 0.014 rad by its end): it
   * lengthens that phase by 0.2 % and starts the swing 0.014 rad up; measured net -0.3 % */
  CHECK_REL(phi_hi, phi_max, 0.02, "mu = 0.3: rolling amplitude (rad)");
  /* it swings about the bottom: as far to -y as to +y (rolling does not dissipate) */
  CHECK_REL(-phi_lo, phi_hi, 0.02, "mu = 0.3: swing to -y against swing to +y (rad)");
  CHECK_REL(w_mean, vw / c.r, 0.01, "mu = 0.3: mean spin Omega R / r (rad/s)");
  CHECK(slip_after < 0.01 * vw, "mu = 0.3: slip %.3e m/s while rolling, want < 1 %% of %.4f",
        slip_after, vw);
  tb_sim_free(&c.s);
}

/* Friction limit: while it slides, (R-r) phi'' = mu g cos(phi) - g sin(phi) is a pendulum about
 * phi* = atan(mu), started at phi = 0 at rest: phi = phi* (1 - cos(t sqrt(g / (R-r)))), so the wall
 * cannot carry it beyond 2 phi*, and on average it sits at phi*. The torque mu N r spins it up:
 * r w_x = 5/2 mu g t (cos(phi) = 1 to 2e-4). Checked over one pendulum period, 0.626 s. */
static void check_friction_limit(void) {
  const double mu = 0.01, g = 9.81;
  carry_sim c;
  if (carry_init(&c, mu)) {
    CHECK(0, "mu = 0.01: init failed");
    return;
  }
  const double Rc = c.R - c.r, phi_star = atan(mu), tp = 2 * PI * sqrt(Rc / g);
  const long nsteps = (long)(tp / c.s.dt);
  double phi, slip, phi_hi = 0, phisum = 0, slip_min = INFINITY;
  double st = 0, sw = 0, stt = 0, stw = 0;
  tb_err err;
  tb_err_clear(&err);
  for (long k = 0; k < nsteps; k++) {
    if (tb_sim_run(&c.s, 1, &err)) {
      CHECK(0, "mu = 0.01: run failed: %s", err.msg);
      break;
    }
    const double t = tb_sim_time(&c.s), rw = c.r * c.s.g.wx[0];
    carry_state(&c, &phi, &slip);
    if (phi > phi_hi) phi_hi = phi;
    if (slip < slip_min) slip_min = slip;
    phisum += phi;
    st += t, sw += rw, stt += t * t, stw += t * rw;
  }
  const double n = (double)nsteps, rate = (n * stw - st * sw) / (n * stt - st * st);
  const double phi_mean = phisum / n;
  printf("mu = 0.01: mean angle %.5f rad (atan mu = %.5f, %+.2e); highest %.5f rad (2 atan mu = "
         "%.5f, %+.2e); spin-up r dw/dt %.5f m/s^2 (5/2 mu g = %.5f, %+.2e); slip >= %.3f m/s\n",
         phi_mean, phi_star, phi_mean / phi_star - 1, phi_hi, 2 * phi_star,
         phi_hi / (2 * phi_star) - 1, rate, 2.5 * mu * g, rate / (2.5 * mu * g) - 1, slip_min);
  CHECK_REL(phi_mean, phi_star, 0.02, "mu = 0.01: mean angle while sliding, atan(mu) (rad)");
  CHECK_REL(phi_hi, 2 * phi_star, 0.02, "mu = 0.01: highest angle, 2 atan(mu) (rad)");
  CHECK_REL(rate, 2.5 * mu * g, 0.01, "mu = 0.01: spin-up rate r dw/dt (m/s^2)");
  CHECK(slip_min > 0.5 * c.omega * c.R, "mu = 0.01: slip fell to %.3e m/s: it should still slide",
        slip_min);
  tb_sim_free(&c.s);
}

int main(void) {
  check_carried();
  check_friction_limit();
  TEST_DONE();
}
