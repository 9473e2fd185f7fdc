/* Couplings through the C interface (README, "Couplings"): two gears on hinges to the
 * ground mesh with ratio -2; dragging the pinion turns the wheel to -2 * theta + offset,
 * the offset computed here from the placement, and the wheel's angle read back from its
 * 4x4 pose; the same pair from a file (argv[1], data/assemblies/gear-pair.json). Then
 * the errors: a coupling naming a joint that does not exist, a kind that does not exist. Plain C99, as c_api_test.c: every failed check is printed and the
 * program exits non-zero. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "c_check.h"
#include "constraint_c.h"

static const double kPi = 3.14159265358979323846;

static double wrapped(double a) { return remainder(a, 2 * kPi); }

/* The row-major pose of a turn by `angle` about z, moved to (x, 0, 0). */
static void rot_z_at(double angle, double x, double pose[16]) {
  memset(pose, 0, 16 * sizeof(double));
  pose[0] = cos(angle);
  pose[1] = -sin(angle);
  pose[3] = x;
  pose[4] = sin(angle);
  pose[5] = cos(angle);
  pose[10] = 1;
  pose[15] = 1;
}

static double angle_of(const double pose[16]) { return atan2(pose[4], pose[0]); }

/* Ground, pinion on hinge P at the origin, wheel on hinge W at x = 3. */
static constraint_assembly* gear_pair(const char* joint_b, const double* offset) {
  constraint_assembly* a = constraint_assembly_create();
  constraint_frame origin = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}};
  constraint_frame wheel_pivot = {{3, 0, 0}, {0, 0, 1}, {1, 0, 0}};
  CHECK(a != NULL, "create");
  CHECK(constraint_add_body(a, "ground", 1) == CONSTRAINT_OK, "add ground");
  CHECK(constraint_add_body(a, "pinion", 0) == CONSTRAINT_OK, "add pinion");
  CHECK(constraint_add_body(a, "wheel", 0) == CONSTRAINT_OK, "add wheel");
  CHECK(constraint_add_joint(a, "P", "revolute", "ground", &origin, "pinion", &origin) == CONSTRAINT_OK, "P");
  CHECK(constraint_add_joint(a, "W", "revolute", "ground", &wheel_pivot, "wheel", &origin) == CONSTRAINT_OK, "W");
  CHECK(constraint_add_coupling(a, "mesh", "gear", "P", 0, joint_b, 0, -2.0, offset) == CONSTRAINT_OK,
        constraint_last_error(a));
  return a;
}

static void dragging_the_pinion_turns_the_wheel(void) {
  const double ratio = -2.0, p0 = 0.3, w0 = 0.5;
  const double offset = w0 - ratio * p0; /* what the placement shows */
  double pose[16], value = 0, reached = 0;
  int modes = -1, k;
  constraint_drag_outcome outcome = CONSTRAINT_DRAG_INFEASIBLE;
  constraint_assembly* a = gear_pair("W", NULL);
  rot_z_at(p0, 0, pose);
  CHECK(constraint_set_placement(a, "pinion", pose) == CONSTRAINT_OK, constraint_last_error(a));
  rot_z_at(w0, 3, pose);
  CHECK(constraint_set_placement(a, "wheel", pose) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(modes >= 1, "a mode");
  CHECK(constraint_get_pose(a, -1, "wheel", pose) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(fabs(wrapped(angle_of(pose) - w0)) < 1e-9, "the wheel where it was placed");
  for (k = 1; k <= 6; ++k) {
    const double p = p0 + 0.2 * k;
    char what[96];
    CHECK(constraint_drag(a, "P.theta", p, &outcome, &reached) == CONSTRAINT_OK, constraint_last_error(a));
    CHECK(outcome == CONSTRAINT_DRAG_REACHED, constraint_last_message(a));
    CHECK(fabs(reached - p) < 1e-12, "reached the value");
    CHECK(constraint_get_pose(a, -1, "wheel", pose) == CONSTRAINT_OK, constraint_last_error(a));
    snprintf(what, sizeof what, "step %d: wheel at -2 * theta + offset (pose)", k);
    CHECK(fabs(wrapped(angle_of(pose) - (ratio * p + offset))) < 1e-9, what);
    CHECK(fabs(pose[3] - 3) < 1e-12 && fabs(pose[7]) < 1e-12, "the wheel on its pivot");
    CHECK(constraint_get_joint_value(a, -1, "W.theta", &value) == CONSTRAINT_OK, constraint_last_error(a));
    snprintf(what, sizeof what, "step %d: W.theta at -2 * theta + offset", k);
    CHECK(fabs(wrapped(value - (ratio * p + offset))) < 1e-9, what);
  }
  constraint_assembly_destroy(a);
}

static void a_given_offset_is_kept(void) {
  /* Offset 0.25 given: the placement (both at identity) does not set it. */
  const double offset = 0.25;
  double value = 0;
  int modes = -1;
  constraint_drag_outcome outcome = CONSTRAINT_DRAG_INFEASIBLE;
  constraint_assembly* a = gear_pair("W", &offset);
  CHECK(constraint_set_motion_modes(a, CONSTRAINT_MOTION_PROJECTION) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(constraint_drag(a, "P.theta", -0.4, &outcome, NULL) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(outcome == CONSTRAINT_DRAG_REACHED, constraint_last_message(a));
  CHECK(constraint_get_joint_value(a, -1, "W.theta", &value) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(fabs(wrapped(value - (-2.0 * -0.4 + offset))) < 1e-9, "the given offset");
  constraint_assembly_destroy(a);
}

static void a_file_brings_its_couplings(const char* path) {
  /* data/assemblies/gear-pair.json: W = -2 P + 0.25. */
  double value = 0;
  int modes = -1;
  constraint_drag_outcome outcome = CONSTRAINT_DRAG_INFEASIBLE;
  constraint_assembly* a = constraint_assembly_create();
  CHECK(constraint_load_file(a, path) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(constraint_drag(a, "P.theta", 0.6, &outcome, NULL) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(outcome == CONSTRAINT_DRAG_REACHED, constraint_last_message(a));
  CHECK(constraint_get_joint_value(a, -1, "W.theta", &value) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(fabs(wrapped(value - (-2.0 * 0.6 + 0.25))) < 1e-9, "the file's coupling");
  constraint_assembly_destroy(a);
}

static void bad_couplings_are_named(void) {
  int modes = -1;
  double nan_offset = NAN;
  constraint_assembly* a = gear_pair("Wx", NULL); /* no joint Wx */
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_INVALID_ARGUMENT, "an unknown joint is refused");
  CHECK(strcmp(constraint_last_error(a), "coupling 'mesh': joint_b: no joint named 'Wx'") == 0,
        constraint_last_error(a));
  CHECK(strchr(constraint_last_error(a), '\n') == NULL, "one line");
  CHECK(constraint_get_dimension(a, &modes) == CONSTRAINT_BAD_STATE, "no solve after the refusal");
  CHECK(constraint_add_coupling(a, "teeth", "worm", "P", 0, "W", 0, 1.0, NULL) == CONSTRAINT_INVALID_ARGUMENT,
        "an unknown kind is refused");
  CHECK(strncmp(constraint_last_error(a), "coupling 'teeth': kind:", 23) == 0, constraint_last_error(a));
  CHECK(constraint_add_coupling(a, "teeth", "gear", "P", 0, "W", 0, 1.0, &nan_offset) ==
            CONSTRAINT_INVALID_ARGUMENT,
        "a NaN offset is refused");
  CHECK(strncmp(constraint_last_error(a), "coupling 'teeth': offset:", 25) == 0, constraint_last_error(a));
  CHECK(constraint_add_coupling(NULL, "x", "gear", "P", 0, "W", 0, 1.0, NULL) == CONSTRAINT_INVALID_ARGUMENT,
        "a NULL handle");
  constraint_assembly_destroy(a);

  a = gear_pair("W", NULL);
  CHECK(constraint_add_coupling(a, "zero", "gear", "P", 0, "W", 0, 0.0, NULL) == CONSTRAINT_OK, "added");
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_INVALID_ARGUMENT, "a zero ratio is refused");
  CHECK(strcmp(constraint_last_error(a), "coupling 'zero': ratio: expected a finite non-zero number, got 0") == 0,
        constraint_last_error(a));
  constraint_assembly_destroy(a);
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s gear-pair.json\n", argv[0]);
    return 2;
  }
  dragging_the_pinion_turns_the_wheel();
  a_given_offset_is_kept();
  a_file_brings_its_couplings(argv[1]);
  bad_couplings_are_named();
  if (failures > 0) {
    fprintf(stderr, "%d checks failed\n", failures);
    return 1;
  }
  printf("all checks passed\n");
  return 0;
}
