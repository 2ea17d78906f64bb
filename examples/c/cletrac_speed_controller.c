/* A speed controller closed around the Cletrac drive through trackdyn's C interface (docs/cosimulation.md).
 *
 * The Gerbert & Olsson brake turn (kb = 1.4) starts from straight running at 4 m/s; its file holds the
 * engine torque constant at the stationary circle's value. Here a PI controller, sampled every 10 ms like
 * a controller in another simulator, sets the engine torque so that the vehicle turns at a target speed
 * of 5 m/s instead. Build:  cc cletrac_speed_controller.c $(pkg-config --cflags --libs trackdyn) -o speed
 * Run:  ./speed SCENARIO.yaml [TARGET_MPS]   (the scenario: examples/scenarios/brake_turn_kb1.4.yaml)
 * Exit status 0 when the speed settled within 0.2 % of the target, 1 otherwise, 2 on an error. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <trackdyn/trackdyn.h>

static int fail(td_model* m, const char* what) {
  fprintf(stderr, "%s: %s\n", what, td_model_last_error(m));
  td_model_free(m);
  return 2;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s SCENARIO.yaml [TARGET_MPS]\n", argv[0]);
    return 2;
  }
  const double target_mps = argc > 2 ? atof(argv[2]) : 5.0;
  char error[1024];
  td_model* m = NULL;
  if (td_model_create_from_file(argv[1], NULL, 0, &m, error, sizeof error) != TD_OK) {
    fprintf(stderr, "%s\n", error);
    return 2;
  }
  size_t engine, speed, yaw;
  if (td_model_find(m, TD_INPUT, "engine_torque_Nm", &engine) != TD_OK) return fail(m, "input");
  if (td_model_find(m, TD_OUTPUT, "speed_mps", &speed) != TD_OK) return fail(m, "output");
  if (td_model_find(m, TD_OUTPUT, "yaw_rate_radps", &yaw) != TD_OK) return fail(m, "output");
  double torque0, duration, v = 0.0, r = 0.0, t = 0.0;
  if (td_model_output_by_name(m, "engine_torque_Nm", &torque0) != TD_OK) return fail(m, "output");
  td_model_duration(m, &duration);

  const double dt = 0.01, kp = 1000.0, ki = 1000.0; /* N m per m/s, N m per m */
  double integral = 0.0;
  for (int k = 0; t < duration - 1e-9; ++k) {
    if (td_model_output(m, speed, &v) != TD_OK) return fail(m, "output");
    const double e = target_mps - v;
    double torque = torque0 + kp * e + ki * (integral + e * dt);
    if (torque > 0.0 && torque < 2000.0) integral += e * dt; /* no wind-up while saturated */
    torque = torque < 0.0 ? 0.0 : torque > 2000.0 ? 2000.0 : torque;
    if (td_model_set_input(m, engine, torque) != TD_OK) return fail(m, "set_input");
    const td_status s = td_model_advance_to(m, (k + 1) * dt);
    if (s != TD_OK) return fail(m, "advance_to");
    td_model_time(m, &t);
    if (k % 100 == 99) {
      td_model_output(m, speed, &v);
      td_model_output(m, yaw, &r);
      printf("t %5.2f s  speed %.4f m/s  yaw rate %.4f rad/s  engine torque %.1f N m\n", t, v, r, torque);
    }
  }
  td_model_output(m, speed, &v);
  td_model_output(m, yaw, &r);
  const char* mode = "";
  td_model_mode(m, &mode);
  printf("final: speed %.4f m/s (target %.2f), radius %.2f m, drive %s\n", v, target_mps, v / r, mode);
  td_model_free(m);
  return fabs(v - target_mps) <= 0.002 * target_mps ? 0 : 1;
}
