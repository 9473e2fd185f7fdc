/* The C interface from a C program: build, solve, read placements, drag, errors and
 * their codes, settings, time limit, cancel, progress, the whole motion set, destroy.
 * Plain C99 and assert-free: every check prints what failed and the program exits
 * non-zero, so ctest reports it. Run under AddressSanitizer (CONSTRAINT_SANITIZE),
 * it also shows that nothing leaks. */
#define _POSIX_C_SOURCE 199309L /* clock_gettime, nanosleep */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "c_check.h"
#include "constraint_c.h"

static constraint_frame at(double x, double y) {
  constraint_frame f = {{x, y, 0}, {0, 0, 1}, {1, 0, 0}};
  return f;
}

/* A slider-crank: crank 1 at 0.4 rad, rod 3, slider on the x axis. */
static constraint_assembly* slider_crank(void) {
  constraint_assembly* a = constraint_assembly_create();
  constraint_frame origin = at(0, 0), pin = at(1, 0), rod_end = at(3, 0);
  constraint_frame along_x = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  CHECK(constraint_add_body(a, "ground", 1) == CONSTRAINT_OK, "add ground");
  CHECK(constraint_add_body(a, "crank", 0) == CONSTRAINT_OK, "add crank");
  CHECK(constraint_add_body(a, "rod", 0) == CONSTRAINT_OK, "add rod");
  CHECK(constraint_add_body(a, "slider", 0) == CONSTRAINT_OK, "add slider");
  CHECK(constraint_add_joint(a, "A", "revolute", "ground", &origin, "crank", &origin) == CONSTRAINT_OK, "A");
  CHECK(constraint_add_joint(a, "B", "revolute", "crank", &pin, "rod", NULL) == CONSTRAINT_OK, "B");
  CHECK(constraint_add_joint(a, "C", "revolute", "rod", &rod_end, "slider", NULL) == CONSTRAINT_OK, "C");
  CHECK(constraint_add_joint(a, "S", "prismatic", "ground", &along_x, "slider", &along_x) == CONSTRAINT_OK, "S");
  CHECK(constraint_set_range(a, "S.d", -5, 5) == CONSTRAINT_OK, "range");
  CHECK(constraint_set_value(a, "A.theta", 0.4) == CONSTRAINT_OK, "drive");
  return a;
}

static void solves_and_reads_placements(void) {
  constraint_assembly* a = slider_crank();
  int modes = -1, dimension = -2, certified = 0;
  double pose[16], value = 0;
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(modes == 2, "two modes");
  CHECK(constraint_get_dimension(a, &dimension) == CONSTRAINT_OK && dimension == 0, "rigid");
  CHECK(constraint_get_certified(a, 0, &certified) == CONSTRAINT_OK && certified == 1, "certified");
  /* The slider sits at cos 0.4 ± sqrt(9 − sin² 0.4). With every body at identity in the
   * host, the mode ahead comes first: behind, the rod is turned by about π. */
  {
    const double ahead = cos(0.4) + sqrt(9 - sin(0.4) * sin(0.4));
    const double behind = cos(0.4) - sqrt(9 - sin(0.4) * sin(0.4));
    const char* bodies[4] = {"ground", "crank", "rod", "slider"};
    double other[4][16];
    int b;
    CHECK(constraint_get_pose(a, 0, "slider", pose) == CONSTRAINT_OK, "pose 0");
    CHECK(fabs(pose[3] - ahead) < 1e-9, "nearest mode first: the slider ahead");
    CHECK(constraint_get_pose(a, 1, "slider", pose) == CONSTRAINT_OK, "pose 1");
    CHECK(fabs(pose[3] - behind) < 1e-9, "the other mode: the slider behind");
    /* Show the other mode in the host: it is nearest at the next solve. */
    for (b = 0; b < 4; ++b) {
      CHECK(constraint_get_pose(a, 1, bodies[b], other[b]) == CONSTRAINT_OK, "pose of mode 1");
    }
    for (b = 0; b < 4; ++b) {
      CHECK(constraint_set_placement(a, bodies[b], other[b]) == CONSTRAINT_OK, "placement");
    }
    CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK, "solve again");
    CHECK(constraint_get_pose(a, -1, "slider", pose) == CONSTRAINT_OK, "current pose");
    CHECK(fabs(pose[3] - behind) < 1e-9, "the shown mode is now current");
  }
  CHECK(constraint_get_joint_value(a, -1, "A.theta", &value) == CONSTRAINT_OK && fabs(value - 0.4) < 1e-15,
        "joint value");
  constraint_assembly_destroy(a);
}

static void drags_and_diagnoses(void) {
  constraint_assembly* a = slider_crank();
  constraint_drag_outcome outcome = CONSTRAINT_DRAG_INFEASIBLE;
  double reached = 0, pose[16];
  int dof = -1, redundant = -1, modes = 0;
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK, "solve");
  CHECK(constraint_drag(a, "A.theta", 1.2, &outcome, &reached) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(outcome == CONSTRAINT_DRAG_REACHED && fabs(reached - 1.2) < 1e-15, "drag reached");
  CHECK(constraint_get_pose(a, -1, "slider", pose) == CONSTRAINT_OK, "pose after drag");
  CHECK(fabs(pose[3] - (cos(1.2) + sqrt(9 - sin(1.2) * sin(1.2)))) < 1e-9, "same branch after drag");
  CHECK(constraint_diagnose(a, &dof, &redundant) == CONSTRAINT_OK, "diagnose");
  CHECK(dof == 0 && redundant == 0, constraint_last_message(a));
  /* An unknown variable is not found; a bad value for a known one is an invalid argument. */
  CHECK(constraint_drag(a, "Z.theta", 1.0, &outcome, &reached) == CONSTRAINT_NOT_FOUND, "drag an unknown variable");
  CHECK(strstr(constraint_last_error(a), "Z.theta") != NULL, constraint_last_error(a));
  CHECK(constraint_drag(a, "A.theta", NAN, &outcome, &reached) == CONSTRAINT_INVALID_ARGUMENT, "drag to NaN");
  constraint_assembly_destroy(a);
}

/* Drags far away end, and bounded: an angle modulo 2*pi, a length refused up front. */
static void drags_to_far_targets(void) {
  constraint_assembly* a = slider_crank();
  constraint_drag_outcome outcome = CONSTRAINT_DRAG_INFEASIBLE;
  double reached = 0, value = 0;
  const double turn = 6.283185307179586;
  int modes = 0;
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK, "solve");
  /* 1e300 is the angle fmod(1e300, 2 pi) (exact); the crank turns less than once. */
  CHECK(constraint_drag(a, "A.theta", 1e300, &outcome, &reached) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(outcome == CONSTRAINT_DRAG_REACHED, constraint_last_message(a));
  CHECK(fabs(remainder(reached - fmod(1e300, turn), turn)) < 1e-12, "reached 1e300 modulo 2 pi");
  CHECK(fabs(reached - 0.4) < turn, "less than a turn");
  CHECK(constraint_get_joint_value(a, -1, "A.theta", &value) == CONSTRAINT_OK && value == reached,
        "the crank is where the drag says");
  CHECK(constraint_drag(a, "A.theta", -1e300, &outcome, &reached) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(outcome == CONSTRAINT_DRAG_REACHED, constraint_last_message(a));
  CHECK(fabs(remainder(reached - fmod(-1e300, turn), turn)) < 1e-12, "reached -1e300 modulo 2 pi");
  CHECK(constraint_drag(a, "A.theta", INFINITY, &outcome, &reached) == CONSTRAINT_INVALID_ARGUMENT, "inf");
  CHECK(constraint_drag(a, "A.theta", NAN, &outcome, &reached) == CONSTRAINT_INVALID_ARGUMENT, "nan");
  CHECK(constraint_get_joint_value(a, -1, "A.theta", &value) == CONSTRAINT_OK && value == reached,
        "not moved by a refused drag");
  constraint_assembly_destroy(a);
}

/* A placement for a body that does not exist is refused, and the handle still solves. */
static void refuses_a_placement_of_an_unknown_body(void) {
  constraint_assembly* a = slider_crank();
  const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  int modes = 0;
  CHECK(constraint_set_placement(a, "slidr", identity) == CONSTRAINT_NOT_FOUND, "unknown body");
  CHECK(strstr(constraint_last_error(a), "slidr") != NULL, constraint_last_error(a));
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK && modes == 2, constraint_last_error(a));
  CHECK(constraint_set_placement(a, "nobody", identity) == CONSTRAINT_NOT_FOUND, "unknown body after solve");
  CHECK(constraint_set_placement(a, "slider", identity) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK && modes == 2, constraint_last_error(a));
  constraint_assembly_destroy(a);
}

static void reports_errors(void) {
  constraint_assembly* a = constraint_assembly_create();
  int modes = 0;
  double pose[16];
  CHECK(constraint_get_pose(a, 0, "x", pose) == CONSTRAINT_BAD_STATE, "pose before solve");
  CHECK(strstr(constraint_last_error(a), "solve") != NULL, constraint_last_error(a));
  CHECK(constraint_add_joint(a, "j", "hinge", "a", NULL, "b", NULL) == CONSTRAINT_INVALID_ARGUMENT, "type");
  CHECK(strstr(constraint_last_error(a), "hinge") != NULL, constraint_last_error(a));
  CHECK(constraint_add_body(a, "a", 1) == CONSTRAINT_OK, "body a");
  CHECK(constraint_add_joint(a, "j", "revolute", "a", NULL, "nobody", NULL) == CONSTRAINT_OK, "joint j");
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_INVALID_ARGUMENT, "unknown body");
  CHECK(strstr(constraint_last_error(a), "nobody") != NULL, constraint_last_error(a));
  CHECK(constraint_set_value(a, "k.theta", 1) == CONSTRAINT_NOT_FOUND, "unknown variable");
  CHECK(constraint_set_range(a, "j.theta", 2, 1) == CONSTRAINT_INVALID_ARGUMENT, "lo > hi");
  CHECK(constraint_set_range(a, "j.theta", -1e308, 1e308) == CONSTRAINT_INVALID_ARGUMENT, "width overflows");
  CHECK(strstr(constraint_last_error(a), "j.theta: range") != NULL, constraint_last_error(a));
  CHECK(constraint_load_file(a, "/nonexistent/file.json") == CONSTRAINT_INVALID_ARGUMENT, "missing file");
  CHECK(strstr(constraint_last_error(a), "/nonexistent/file.json") != NULL, constraint_last_error(a));
  CHECK(constraint_solve(NULL, &modes) == CONSTRAINT_INVALID_ARGUMENT, "null handle");
  CHECK(constraint_add_body(a, "b", 0) == CONSTRAINT_OK && strcmp(constraint_last_error(a), "") == 0,
        "error cleared after success");
  constraint_assembly_destroy(a);
  constraint_assembly_destroy(NULL);
}

static void loads_a_file(const char* path) {
  constraint_assembly* a = constraint_assembly_create();
  int modes = 0, dimension = -2;
  CHECK(constraint_load_file(a, path) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(constraint_get_dimension(a, &dimension) == CONSTRAINT_OK && dimension == 1, "four-bar moves");
  /* At the placement (every body at identity: the crank angle the coarse search's
   * nearest point shows) the freedom is held: both branches of the four-bar there. */
  CHECK(modes == 2, "both modes at the held angle");
  constraint_assembly_destroy(a);
}

/* Separate handles on separate threads: each solves its own slider-crank. */
static void* solve_on_a_thread(void* result) {
  constraint_assembly* a = slider_crank();
  int modes = 0, step;
  constraint_drag_outcome outcome;
  double reached;
  *(int*)result = constraint_solve(a, &modes) == CONSTRAINT_OK && modes == 2;
  for (step = 1; step <= 10 && *(int*)result; ++step) {
    *(int*)result = constraint_drag(a, "A.theta", 0.4 + 0.1 * step, &outcome, &reached) == CONSTRAINT_OK &&
                    outcome == CONSTRAINT_DRAG_REACHED;
  }
  constraint_assembly_destroy(a);
  return NULL;
}

static void separate_handles_on_separate_threads(void) {
  pthread_t threads[4];
  int ok[4] = {0, 0, 0, 0};
  int t;
  for (t = 0; t < 4; ++t) CHECK(pthread_create(&threads[t], NULL, solve_on_a_thread, &ok[t]) == 0, "thread");
  for (t = 0; t < 4; ++t) {
    pthread_join(threads[t], NULL);
    CHECK(ok[t], "a thread's solve and drags");
  }
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The planar crank-rocker of data/assemblies/four-bar.json: crank 1, coupler 3, rocker
 * 2.5, ground 3.5. It moves (one degree of freedom); at sigma 1e-6 its motion would take
 * tens of seconds to search. */
static constraint_assembly* four_bar(double sigma) {
  constraint_assembly* a = constraint_assembly_create();
  constraint_frame origin = at(0, 0), crank_pin = at(1, 0), coupler_end = at(3, 0);
  constraint_frame rocker_pin = at(2.5, 0), ground_pivot = at(3.5, 0);
  CHECK(constraint_add_body(a, "ground", 1) == CONSTRAINT_OK, "add ground");
  CHECK(constraint_add_body(a, "crank", 0) == CONSTRAINT_OK, "add crank");
  CHECK(constraint_add_body(a, "coupler", 0) == CONSTRAINT_OK, "add coupler");
  CHECK(constraint_add_body(a, "rocker", 0) == CONSTRAINT_OK, "add rocker");
  CHECK(constraint_add_joint(a, "A", "revolute", "ground", &origin, "crank", &origin) == CONSTRAINT_OK, "A");
  CHECK(constraint_add_joint(a, "B", "revolute", "crank", &crank_pin, "coupler", &origin) == CONSTRAINT_OK, "B");
  CHECK(constraint_add_joint(a, "C", "revolute", "coupler", &coupler_end, "rocker", &rocker_pin) == CONSTRAINT_OK, "C");
  CHECK(constraint_add_joint(a, "D", "revolute", "ground", &ground_pivot, "rocker", &origin) == CONSTRAINT_OK, "D");
  CHECK(constraint_set_sigma(a, sigma) == CONSTRAINT_OK, "sigma");
  /* Its whole motion is searched (the long solve of the tests below); at the placement
   * its freedom would be held and the solve would take milliseconds. */
  CHECK(constraint_set_motion_modes(a, CONSTRAINT_MOTION_PROJECTION) == CONSTRAINT_OK, "projection");
  return a;
}

/* The CAD question (the default): parts, each with its dimension and modes. Two
 * slider-cranks would be two parts; one is one part of two modes, rigid. */
static void reports_the_parts(void) {
  constraint_assembly* a = slider_crank();
  int modes = 0, count = -1, dimension = -2, part_modes = -1, joints = -1;
  CHECK(constraint_get_part_count(a, &count) == CONSTRAINT_BAD_STATE, "parts before solve");
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK && modes == 2, constraint_last_error(a));
  CHECK(constraint_get_part_count(a, &count) == CONSTRAINT_OK && count == 1, "one part");
  CHECK(constraint_get_part(a, 0, &dimension, &part_modes, &joints) == CONSTRAINT_OK, "part 0");
  CHECK(dimension == 0 && part_modes == 2 && joints == 4, "part 0: rigid, two modes, four joints");
  CHECK(constraint_get_part(a, 1, NULL, NULL, NULL) == CONSTRAINT_NOT_FOUND, "part 1 of 1");
  CHECK(constraint_set_motion_modes(a, CONSTRAINT_MOTION_AT_PLACEMENT) == CONSTRAINT_OK, "at placement");
  constraint_assembly_destroy(a);
}

/* Codes, not messages: a host branches on them. */
static void maps_each_error_to_its_code(void) {
  constraint_assembly* a = slider_crank();
  constraint_drag_outcome outcome;
  double reached = 0, value = 0, pose[16];
  int modes = 0, dof = 0;
  CHECK(constraint_drag(a, "A.theta", 1.0, &outcome, &reached) == CONSTRAINT_BAD_STATE, "drag before solve");
  CHECK(constraint_diagnose(a, &dof, NULL) == CONSTRAINT_BAD_STATE, "diagnose before solve");
  CHECK(constraint_get_dimension(a, &modes) == CONSTRAINT_BAD_STATE, "dimension before solve");
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK && modes == 2, constraint_last_error(a));
  CHECK(constraint_get_pose(a, 0, "nobody", pose) == CONSTRAINT_NOT_FOUND, "unknown body");
  CHECK(constraint_get_joint_value(a, 0, "Z.theta", &value) == CONSTRAINT_NOT_FOUND, "unknown variable");
  CHECK(constraint_select_mode(a, 2) == CONSTRAINT_NOT_FOUND, "mode 2 of 2");
  CHECK(constraint_drag(a, "Z.theta", 1.0, &outcome, &reached) == CONSTRAINT_NOT_FOUND, "drag unknown");
  CHECK(constraint_drag(a, "A.theta", INFINITY, &outcome, &reached) == CONSTRAINT_INVALID_ARGUMENT, "drag to inf");
  CHECK(constraint_set_rho(a, 2) == CONSTRAINT_INVALID_ARGUMENT, "bad setting");
  constraint_assembly_destroy(a);
}

/* Every setter refuses what is out of range or not finite, naming the setting. */
static void settings_refuse_bad_values(void) {
  constraint_assembly* a = slider_crank();
  int modes = 0;
#define REFUSED(call, name)                                                      \
  do {                                                                           \
    CHECK((call) == CONSTRAINT_INVALID_ARGUMENT, #call);                         \
    CHECK(strstr(constraint_last_error(a), name) != NULL, constraint_last_error(a)); \
  } while (0)
  REFUSED(constraint_set_sigma(a, NAN), "sigma");
  REFUSED(constraint_set_sigma(a, -1e-3), "sigma");
  REFUSED(constraint_set_sigma(a, INFINITY), "sigma");
  REFUSED(constraint_set_rho(a, NAN), "rho");
  REFUSED(constraint_set_rho(a, -0.5), "rho");
  REFUSED(constraint_set_rho(a, 1.0), "rho");
  REFUSED(constraint_set_threads(a, 0), "threads");
  REFUSED(constraint_set_threads(a, -2), "threads");
  REFUSED(constraint_set_threads(a, 1025), "threads");
  REFUSED(constraint_set_strategy(a, "fast"), "strategy");
  REFUSED(constraint_set_strategy(a, NULL), "strategy");
  REFUSED(constraint_set_max_boxes(a, -1), "max_boxes");
  REFUSED(constraint_set_max_memory(a, -1), "max_memory");
  REFUSED(constraint_set_time_limit(a, NAN), "time_limit");
  REFUSED(constraint_set_time_limit(a, -1), "time_limit");
  REFUSED(constraint_set_time_limit(a, INFINITY), "time_limit");
  REFUSED(constraint_set_motion_modes(a, 7), "motion_modes");
  REFUSED(constraint_set_motion_modes(a, -1), "motion_modes");
#undef REFUSED
  CHECK(constraint_set_rho(NULL, 0.5) == CONSTRAINT_INVALID_ARGUMENT, "null handle");
  CHECK(constraint_set_time_limit(NULL, 1) == CONSTRAINT_INVALID_ARGUMENT, "null handle");
  /* In range, each is taken, and the assembly still solves with them. */
  CHECK(constraint_set_sigma(a, 1e-3) == CONSTRAINT_OK, "sigma");
  CHECK(constraint_set_rho(a, 0.25) == CONSTRAINT_OK, "rho");
  CHECK(constraint_set_threads(a, 2) == CONSTRAINT_OK, "threads");
  CHECK(constraint_set_strategy(a, "plain") == CONSTRAINT_OK, "strategy");
  CHECK(constraint_set_max_boxes(a, 0) == CONSTRAINT_OK, "max_boxes");
  CHECK(constraint_set_max_memory(a, (int64_t)1 << 28) == CONSTRAINT_OK, "max_memory");
  CHECK(constraint_set_time_limit(a, 60) == CONSTRAINT_OK, "time_limit");
  CHECK(constraint_set_motion_modes(a, CONSTRAINT_MOTION_WHOLE_SET) == CONSTRAINT_OK, "motion_modes");
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK && modes == 2, constraint_last_error(a));
  constraint_assembly_destroy(a);
}

/* A time limit ends a long solve soon after it, and the message says the search was cut
 * short at the limit. */
static void a_time_limit_cuts_a_long_solve_short(void) {
  constraint_assembly* a = four_bar(1e-6);
  int modes = -1;
  double start, seconds;
  CHECK(constraint_set_time_limit(a, 0.2) == CONSTRAINT_OK, "time limit");
  start = now_s();
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK, constraint_last_error(a));
  seconds = now_s() - start;
  CHECK(seconds >= 0.2 && seconds < 5.0, "returned soon after the limit");
  CHECK(strstr(constraint_last_message(a), "cut short") != NULL, constraint_last_message(a));
  CHECK(strstr(constraint_last_message(a), "time_limit_s = 0.2") != NULL, constraint_last_message(a));
  constraint_assembly_destroy(a);
}

static void* cancel_after_a_while(void* assembly) {
  struct timespec pause = {0, 100 * 1000 * 1000}; /* 0.1 s */
  nanosleep(&pause, NULL);
  constraint_cancel((constraint_assembly*)assembly);
  return NULL;
}

/* A cancel from another thread ends a long solve promptly with CONSTRAINT_CANCELLED. */
static void a_cancel_from_another_thread_ends_a_long_solve(void) {
  constraint_assembly* a = four_bar(1e-6);
  int modes = -1;
  double pose[16], start, seconds;
  pthread_t canceller;
  CHECK(pthread_create(&canceller, NULL, cancel_after_a_while, a) == 0, "thread");
  start = now_s();
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_CANCELLED, "cancelled");
  seconds = now_s() - start;
  pthread_join(canceller, NULL);
  CHECK(seconds >= 0.1 && seconds < 5.0, "stopped soon after the cancel");
  CHECK(modes == -1, "mode count not written");
  CHECK(constraint_get_pose(a, -1, "rocker", pose) == CONSTRAINT_BAD_STATE, "still no solve");
  constraint_assembly_destroy(a);
}

static void cancel_from_the_callback(double fraction, void* assembly) {
  (void)fraction;
  constraint_cancel((constraint_assembly*)assembly);
}

/* A cancelled solve leaves the modes and the selected mode of the solve before. (The
 * cancel comes from the progress callback, so that it always lands inside the solve.) */
static void a_cancelled_solve_keeps_the_last_modes(void) {
  constraint_assembly* a = slider_crank();
  int modes = -1, again = -1, dimension = -2;
  double before[16], after[16];
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK && modes == 2, constraint_last_error(a));
  CHECK(constraint_select_mode(a, 1) == CONSTRAINT_OK, "select mode 1");
  CHECK(constraint_get_pose(a, -1, "slider", before) == CONSTRAINT_OK, "pose before");
  CHECK(constraint_set_progress_callback(a, cancel_from_the_callback, a) == CONSTRAINT_OK, "callback");
  CHECK(constraint_solve(a, &again) == CONSTRAINT_CANCELLED, "cancelled");
  CHECK(again == -1, "mode count not written");
  CHECK(constraint_get_dimension(a, &dimension) == CONSTRAINT_OK && dimension == 0, "dimension kept");
  CHECK(constraint_get_pose(a, -1, "slider", after) == CONSTRAINT_OK, "pose after");
  CHECK(memcmp(before, after, sizeof before) == 0, "the selected mode is still current");
  CHECK(constraint_get_pose(a, 1, "slider", after) == CONSTRAINT_OK, "mode 1 kept");
  CHECK(memcmp(before, after, sizeof before) == 0, "mode 1 as it was");
  CHECK(constraint_set_progress_callback(a, NULL, NULL) == CONSTRAINT_OK, "no callback");
  CHECK(constraint_solve(a, &again) == CONSTRAINT_OK && again == 2, "solves again");
  constraint_assembly_destroy(a);
}

/* A cancel before a solve or drag starts is not lost, and is used up by it. */
static void a_cancel_before_a_solve_stops_that_one(void) {
  constraint_assembly* a = slider_crank();
  constraint_drag_outcome outcome = CONSTRAINT_DRAG_INFEASIBLE;
  double pose[16], value = 0, reached = 0;
  int modes = -1;
  CHECK(constraint_cancel(a) == CONSTRAINT_OK, "cancel");
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_CANCELLED, "cancelled before it started");
  CHECK(constraint_get_pose(a, -1, "slider", pose) == CONSTRAINT_BAD_STATE, "still no solve");
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK && modes == 2, constraint_last_error(a));
  CHECK(constraint_cancel(a) == CONSTRAINT_OK, "cancel");
  CHECK(constraint_drag(a, "A.theta", 1.2, &outcome, &reached) == CONSTRAINT_CANCELLED, "drag cancelled");
  CHECK(constraint_get_joint_value(a, -1, "A.theta", &value) == CONSTRAINT_OK && value == 0.4, "not moved");
  CHECK(constraint_drag(a, "A.theta", 1.2, &outcome, &reached) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(outcome == CONSTRAINT_DRAG_REACHED && reached == 1.2, "the next drag runs");
  /* A cancel leaves the last error alone (another thread may be reading it). */
  CHECK(constraint_set_rho(a, 7) == CONSTRAINT_INVALID_ARGUMENT, "bad rho");
  CHECK(constraint_cancel(a) == CONSTRAINT_OK, "cancel");
  CHECK(strstr(constraint_last_error(a), "rho") != NULL, "the error stays");
  CHECK(constraint_cancel(NULL) == CONSTRAINT_INVALID_ARGUMENT, "null handle");
  constraint_assembly_destroy(a);
}

struct progress_log {
  int calls, decreased, outside, on_the_way;
  double last;
};

static void record_progress(double fraction, void* user) {
  struct progress_log* log = (struct progress_log*)user;
  if (log->calls > 0 && fraction < log->last) log->decreased = 1;
  if (!(fraction >= 0 && fraction <= 1)) log->outside = 1;
  if (fraction > 0 && fraction < 1) log->on_the_way = 1;
  log->last = fraction;
  ++log->calls;
}

/* Progress through the planner's race (strategy auto, the default) and the plain
 * search: never decreasing, in [0, 1], some on the way, 1 at the end. */
static void reports_progress(void) {
  const char* strategies[2] = {"auto", "plain"};
  int s;
  for (s = 0; s < 2; ++s) {
    constraint_assembly* a = four_bar(1e-2);
    struct progress_log log = {0, 0, 0, 0, 0.0};
    int modes = 0;
    double pose[16];
    CHECK(constraint_set_strategy(a, strategies[s]) == CONSTRAINT_OK, "strategy");
    CHECK(constraint_set_progress_callback(a, record_progress, &log) == CONSTRAINT_OK, "callback");
    CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK, constraint_last_error(a));
    CHECK(log.calls > 0 && !log.decreased && !log.outside, strategies[s]);
    CHECK(log.on_the_way, "progress on the way");
    CHECK(log.last == 1.0, "progress reaches 1");
    /* Removing the callback keeps the modes, and nothing more is reported. */
    log.calls = 0;
    CHECK(constraint_set_progress_callback(a, NULL, NULL) == CONSTRAINT_OK, "no callback");
    CHECK(constraint_get_pose(a, 0, "rocker", pose) == CONSTRAINT_OK, "modes kept");
    CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK && log.calls == 0, "no calls without a callback");
    constraint_assembly_destroy(a);
  }
}

/* The whole motion: many modes, each closing the loop (the coupler, 3 long, joins the
 * crank pin and the rocker pin). */
static void answers_the_whole_motion_set(void) {
  constraint_assembly* a = four_bar(1e-2);
  int modes = 0, m, closed = 1;
  CHECK(constraint_set_motion_modes(a, CONSTRAINT_MOTION_WHOLE_SET) == CONSTRAINT_OK, "whole set");
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK, constraint_last_error(a));
  CHECK(modes > 100, "points along the whole motion");
  for (m = 0; m < modes; ++m) {
    double crank = 0, rocker = 0;
    CHECK(constraint_get_joint_value(a, m, "A.theta", &crank) == CONSTRAINT_OK, "crank");
    CHECK(constraint_get_joint_value(a, m, "D.theta", &rocker) == CONSTRAINT_OK, "rocker");
    {
      const double dx = 3.5 + 2.5 * cos(rocker) - cos(crank), dy = 2.5 * sin(rocker) - sin(crank);
      if (fabs(sqrt(dx * dx + dy * dy) - 3) > 1e-8) closed = 0;
    }
  }
  CHECK(closed, "every mode closes the loop");
  CHECK(constraint_set_motion_modes(a, CONSTRAINT_MOTION_PROJECTION) == CONSTRAINT_OK, "projection");
  CHECK(constraint_solve(a, &modes) == CONSTRAINT_OK && modes == 1, "one mode again");
  constraint_assembly_destroy(a);
}

/* The library's version string agrees with the header's macros. */
static void reports_its_version(void) {
  char expected[32];
  snprintf(expected, sizeof expected, "%d.%d.%d", CONSTRAINT_VERSION_MAJOR,
           CONSTRAINT_VERSION_MINOR, CONSTRAINT_VERSION_PATCH);
  CHECK(constraint_version() != NULL && strcmp(constraint_version(), expected) == 0,
        "constraint_version() matches CONSTRAINT_VERSION_MAJOR/MINOR/PATCH");
}

/* Inverse kinematics of the UR5 (its file's arm): the target is the forward kinematics
 * of planted joint values, written here with plain 4x4 products of its DH parameters. */
static void ur5_forward(const double q[6], double t[16]) {
  static const double d[6] = {0.089459, 0, 0, 0.10915, 0.09465, 0.0823};
  static const double a[6] = {0, -0.425, -0.39225, 0, 0, 0};
  static const double alpha[6] = {1.5707963267948966, 0, 0, 1.5707963267948966, -1.5707963267948966, 0};
  double m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  for (int i = 0; i < 6; ++i) {
    const double ct = cos(q[i]), st = sin(q[i]), ca = cos(alpha[i]), sa = sin(alpha[i]);
    /* Rz(theta) Tz(d) Rx(alpha) Tx(a) */
    const double link[16] = {ct, -st * ca, st * sa, a[i] * ct, st, ct * ca, -ct * sa, a[i] * st,
                             0, sa, ca, d[i], 0, 0, 0, 1};
    double out[16];
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        out[4 * r + c] = 0;
        for (int k = 0; k < 4; ++k) out[4 * r + c] += m[4 * r + k] * link[4 * k + c];
      }
    for (int k = 0; k < 16; ++k) m[k] = out[k];
  }
  for (int k = 0; k < 16; ++k) t[k] = m[k];
}

static void solves_inverse_kinematics(const char* arm) {
  constraint_ik* ik = constraint_ik_create(arm);
  CHECK(ik != NULL && constraint_ik_last_error(ik)[0] == '\0', constraint_ik_last_error(ik));
  int n = 0;
  CHECK(constraint_ik_get_variable_count(ik, &n) == CONSTRAINT_OK && n == 6, "six variables");
  const double planted[6] = {0.3, -1.2, 1.5, -0.8, 1.1, 0.4};
  double targets[32];
  ur5_forward(planted, targets);
  for (int k = 0; k < 16; ++k) targets[16 + k] = (k % 5 == 0) ? 1.0 : 0.0;
  targets[16 + 3] = 5.0; /* 5 m away: out of the UR5's reach */
  int counts[2] = {-1, -1};
  CHECK(constraint_ik_solve(ik, targets, 2, 2, counts) == CONSTRAINT_OK, constraint_ik_last_error(ik));
  CHECK(counts[0] == 8, "eight solutions");
  int found = 0;
  for (int s = 0; s < counts[0]; ++s) {
    double q[6];
    int certified = 0;
    double residual = 1;
    CHECK(constraint_ik_get_solution(ik, 0, s, q, &certified, &residual) == CONSTRAINT_OK, "solution");
    CHECK(certified == 1 && residual < 1e-9, "certified, closing");
    double d = 0;
    for (int k = 0; k < 6; ++k) {
      const double diff = fabs(remainder(q[k] - planted[k], 2 * 3.141592653589793));
      if (diff > d) d = diff;
    }
    if (d < 1e-7) found = 1;
  }
  CHECK(found, "the planted joint values are a solution");
  int unreachable = 0, complete = 0;
  CHECK(constraint_ik_get_reach(ik, 1, &unreachable, &complete) == CONSTRAINT_OK, "reach");
  CHECK(counts[1] == 0 && unreachable == 1 && complete == 1, "proven out of reach");
  int motions = -1;
  CHECK(constraint_ik_get_self_motion(ik, 0, &motions) == CONSTRAINT_OK && motions == 0, "no self-motion");
  CHECK(constraint_ik_get_self_motion(ik, 2, &motions) == CONSTRAINT_NOT_FOUND, "no target 2");
  CHECK(constraint_ik_get_solution(ik, 1, 0, NULL, NULL, NULL) == CONSTRAINT_NOT_FOUND, "no solution 0");
  targets[0] = 2.0; /* not a rotation */
  CHECK(constraint_ik_solve(ik, targets, 1, 1, NULL) == CONSTRAINT_INVALID_ARGUMENT, "bad target");
  CHECK(strstr(constraint_ik_last_error(ik), "targets[0]") != NULL, constraint_ik_last_error(ik));
  constraint_ik_destroy(ik);
  constraint_ik* missing = constraint_ik_create("/nonexistent/arm.json");
  CHECK(missing != NULL && strstr(constraint_ik_last_error(missing), "/nonexistent/arm.json") != NULL,
        "a missing file is named");
  CHECK(constraint_ik_get_variable_count(missing, &n) == CONSTRAINT_BAD_STATE, "unusable handle");
  constraint_ik_destroy(missing);
  constraint_ik_destroy(NULL);
}

int main(int argc, char** argv) {
  reports_its_version();
  reports_the_parts();
  solves_and_reads_placements();
  drags_and_diagnoses();
  reports_errors();
  drags_to_far_targets();
  refuses_a_placement_of_an_unknown_body();
  separate_handles_on_separate_threads();
  maps_each_error_to_its_code();
  settings_refuse_bad_values();
  a_time_limit_cuts_a_long_solve_short();
  a_cancel_from_another_thread_ends_a_long_solve();
  a_cancelled_solve_keeps_the_last_modes();
  a_cancel_before_a_solve_stops_that_one();
  reports_progress();
  answers_the_whole_motion_set();
  if (argc > 1) loads_a_file(argv[1]);
  if (argc > 2) solves_inverse_kinematics(argv[2]);
  if (failures == 0) printf("c_api_test: all checks passed\n");
  return failures == 0 ? 0 : 1;
}
