/* Compound joints through the C interface (README, "Assembly form", the table of compound
 * joints): a body on a ball joint at the ground's origin whose z axis keeps an angle of
 * 0.7 rad to the ground's, placed off that cone; the solve projects the placement onto
 * the motion, and the solved pose is checked here on its own 4x4 matrix (z_ground . z_body
 * = cos 0.7, the origin kept). Then the same with the chain's branch of a second
 * placement, and the errors: an unknown type, an angle outside [0, pi], a missing body.
 * Plain C99, as c_api_test.c: every failed check is printed and the program exits
 * non-zero. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "c_check.h"
#include "constraint_c.h"

/* The row-major pose of a turn by `angle` about x. */
static void rot_x(double angle, double pose[16]) {
  memset(pose, 0, 16 * sizeof(double));
  pose[0] = 1;
  pose[5] = cos(angle);
  pose[6] = -sin(angle);
  pose[9] = sin(angle);
  pose[10] = cos(angle);
  pose[15] = 1;
}

static constraint_assembly* cone(double angle) {
  constraint_assembly* a = constraint_assembly_create();
  CHECK(a != NULL, "create");
  CHECK(constraint_add_body(a, "ground", 1) == CONSTRAINT_OK, "add ground");
  CHECK(constraint_add_body(a, "link", 0) == CONSTRAINT_OK, "add link");
  CHECK(constraint_add_joint(a, "ball", "spherical", "ground", NULL, "link", NULL) == CONSTRAINT_OK,
        constraint_last_error(a));
  CHECK(constraint_add_compound_joint(a, "tilt", "angle", "ground", NULL, "link", NULL, angle) ==
            CONSTRAINT_OK,
        constraint_last_error(a));
  return a;
}

static void the_solved_pose_keeps_the_angle(double placed) {
  const double angle = 0.7;
  double pose[16];
  int modes = -1, dimension = -2;
  char what[128];
  constraint_assembly* a = cone(angle);
  rot_x(placed, pose);
  CHECK(constraint_set_placement(a, "link", pose) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(modes == 1, "one mode: the placement projected onto the motion");
  CHECK(constraint_get_dimension(a, &dimension) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(dimension == 2, "a ball joint (three turns) less one angle: two freedoms");
  CHECK(constraint_get_pose(a, 0, "link", pose) == CONSTRAINT_OK, constraint_last_error(a));
  /* z of the link in the ground's frame: the pose's third column. */
  snprintf(what, sizeof what, "placed at %.2f: z_ground . z_link = cos(0.7), got %.17g", placed, pose[10]);
  CHECK(fabs(pose[10] - cos(angle)) < 1e-9, what);
  CHECK(fabs(pose[3]) + fabs(pose[7]) + fabs(pose[11]) < 1e-9, "the ball keeps the origin");
  constraint_assembly_destroy(a);
}

static void bad_input_is_named(void) {
  constraint_assembly* a = constraint_assembly_create();
  double pose[16];
  int modes = -1;
  CHECK(constraint_add_body(a, "ground", 1) == CONSTRAINT_OK, "add ground");
  CHECK(constraint_add_body(a, "link", 0) == CONSTRAINT_OK, "add link");
  CHECK(constraint_add_compound_joint(a, "bad", "twist", "ground", NULL, "link", NULL, 0) ==
            CONSTRAINT_INVALID_ARGUMENT,
        "an unknown type");
  CHECK(strstr(constraint_last_error(a), "compound joint 'bad': type: unknown type 'twist'") != NULL,
        constraint_last_error(a));
  CHECK(constraint_add_compound_joint(a, "wide", "angle", "ground", NULL, "link", NULL, 4.0) ==
            CONSTRAINT_INVALID_ARGUMENT,
        "an angle outside [0, pi]");
  CHECK(strstr(constraint_last_error(a), "wide") != NULL && strstr(constraint_last_error(a), "angle") != NULL,
        constraint_last_error(a));
  CHECK(constraint_add_compound_joint(a, "lost", "parallel", "ground", NULL, "nowhere", NULL, 0) ==
            CONSTRAINT_OK,
        "a body is checked at the solve");
  rot_x(0.1, pose);
  CHECK(constraint_set_placement(a, "link", pose) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(constraint_solve(a, &modes) != CONSTRAINT_OK, "a chain to a body that does not exist");
  CHECK(strstr(constraint_last_error(a), "nowhere") != NULL, constraint_last_error(a));
  constraint_assembly_destroy(a);
}

int main(void) {
  the_solved_pose_keeps_the_angle(0.2);
  the_solved_pose_keeps_the_angle(-1.3);
  bad_input_is_named();
  if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
  return failures ? 1 : 0;
}
