/* Embedding libconstraint from C: build a four-bar from bodies and joints, solve it,
 * then drag the crank through a full turn and print the rocker's placement at every
 * step (CSV on stdout). This is all a CAD host needs: create, add, solve, read, drag,
 * destroy, with a status and a message for every call. */
#include <stdio.h>

#include "constraint_c.h"

static constraint_frame pivot(double x) {
  constraint_frame f = {{x, 0, 0}, {0, 0, 1}, {1, 0, 0}};  /* origin, z (the axis), x */
  return f;
}

static int fail(constraint_assembly* a, const char* what) {
  fprintf(stderr, "drag_four_bar: %s: %s\n", what, constraint_last_error(a));
  constraint_assembly_destroy(a);
  return 1;
}

int main(void) {
  constraint_assembly* a = constraint_assembly_create();
  constraint_frame f0 = pivot(0), f1 = pivot(1), f3 = pivot(3), f25 = pivot(2.5), f35 = pivot(3.5);
  double pose[16], angle = 0.0;
  int modes = 0, step;

  /* Parts and mates: ground pivots 3.5 apart, crank 1, coupler 3, rocker 2.5. */
  constraint_add_body(a, "ground", 1);
  constraint_add_body(a, "crank", 0);
  constraint_add_body(a, "coupler", 0);
  constraint_add_body(a, "rocker", 0);
  constraint_add_joint(a, "A", "revolute", "ground", &f0, "crank", &f0);
  constraint_add_joint(a, "B", "revolute", "crank", &f1, "coupler", &f0);
  constraint_add_joint(a, "C", "revolute", "coupler", &f3, "rocker", &f25);
  constraint_add_joint(a, "D", "revolute", "ground", &f35, "rocker", &f0);
  if (constraint_set_value(a, "A.theta", 0.0) != CONSTRAINT_OK) return fail(a, "drive the crank");

  /* Every assembly mode; the one nearest the host's placement (here: all at identity)
   * is current. A four-bar has two: the open and the crossed linkage. */
  if (constraint_solve(a, &modes) != CONSTRAINT_OK) return fail(a, "solve");
  fprintf(stderr, "%s\n", constraint_last_message(a));

  printf("crank,rocker_pin_x,rocker_pin_y,rocker_angle\n");
  for (step = 0; step <= 72; ++step) {
    constraint_drag_outcome outcome;
    double reached;
    angle = 6.283185307179586 * step / 72;
    if (constraint_drag(a, "A.theta", angle, &outcome, &reached) != CONSTRAINT_OK) return fail(a, "drag");
    if (outcome != CONSTRAINT_DRAG_REACHED) {
      fprintf(stderr, "stopped: %s\n", constraint_last_message(a));
      break;
    }
    if (constraint_get_pose(a, -1, "rocker", pose) != CONSTRAINT_OK) return fail(a, "pose");
    constraint_get_joint_value(a, -1, "D.theta", &angle);
    /* The rocker's pin, 2.5 along its x axis: pose (row-major) times (2.5, 0, 0, 1). */
    printf("%.6f,%.9f,%.9f,%.9f\n", reached, pose[3] + 2.5 * pose[0], pose[7] + 2.5 * pose[4], angle);
  }
  constraint_assembly_destroy(a);
  return 0;
}
