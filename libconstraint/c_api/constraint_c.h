/* libconstraint's stable C interface for CAD hosts.
 *
 * A host builds an assembly from its parts (bodies) and mates (joints), solves it, and
 * reads back every assembly mode, the one nearest its current placement first. Handles
 * are opaque; every call returns a status, and constraint_last_error() gives a one-line
 * message for the last failing call on that handle. No C++ exception crosses this
 * interface. A handle must not be used from two threads at once, with one exception:
 * constraint_cancel() may be called from any thread at any time, also while another
 * thread is in constraint_solve() or constraint_drag() on the handle. Separate handles
 * are independent and may be used from separate threads.
 *
 * Conventions: lengths in the host's units; angles in radians; a pose is a 4x4
 * homogeneous matrix as 16 doubles in row-major order, body to world. Joint variables
 * are named "<joint>.<variable>": "pin.theta", "slide.d", "ball.theta2" (see the README,
 * "Assembly form"). Modes are numbered from 0 in order of distance to the placement;
 * the mode index -1 means the current configuration.
 */
#ifndef CONSTRAINT_C_API_CONSTRAINT_C_H_
#define CONSTRAINT_C_API_CONSTRAINT_C_H_

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The version of this header; constraint_version() gives the library's. */
#define CONSTRAINT_VERSION_MAJOR 0
#define CONSTRAINT_VERSION_MINOR 1
#define CONSTRAINT_VERSION_PATCH 0

typedef struct constraint_assembly constraint_assembly;

typedef enum constraint_status {
  CONSTRAINT_OK = 0,
  CONSTRAINT_INVALID_ARGUMENT = 1, /* a bad name, field or value; a file that cannot be read */
  CONSTRAINT_NOT_FOUND = 2,        /* no such body, joint variable or mode */
  CONSTRAINT_BAD_STATE = 3,        /* e.g. reading modes before solving */
  CONSTRAINT_INTERNAL = 4,         /* a bug: please report the message */
  CONSTRAINT_CANCELLED = 5         /* stopped by constraint_cancel(); nothing was changed */
} constraint_status;

/* How an assembly that moves is answered (constraint_set_motion_modes). */
typedef enum constraint_motion_modes {
  CONSTRAINT_MOTION_PROJECTION = 0, /* one mode: the placement projected onto the motion */
  CONSTRAINT_MOTION_WHOLE_SET = 1,  /* a mode at about every sigma along the whole motion */
  /* The CAD question (the default): part by part, the freedoms the placement shows held
   * where it shows them, and every mode of the rest, certified where the system is square;
   * the modes are every part at its nearest, then each other mode of one part. */
  CONSTRAINT_MOTION_AT_PLACEMENT = 2
} constraint_motion_modes;

/* Receives the share of a solve or drag done, in [0, 1]: see
 * constraint_set_progress_callback(). */
typedef void (*constraint_progress_callback)(double fraction, void* user);

typedef enum constraint_drag_outcome {
  CONSTRAINT_DRAG_REACHED = 0,     /* at the value, on the same branch */
  CONSTRAINT_DRAG_BRANCH_ENDS = 1, /* the branch ends before the value; stopped there */
  CONSTRAINT_DRAG_INFEASIBLE = 2   /* nothing assembles at the value (proven); not moved */
} constraint_drag_outcome;

/* A frame on a body, in body coordinates: origin, z axis (the joint axis), x axis. */
typedef struct constraint_frame {
  double origin[3];
  double z[3];
  double x[3];
} constraint_frame;

/* The library's version, "major.minor.patch" (e.g. "0.1.0"); a static string. A host
 * may compare it with the CONSTRAINT_VERSION_* macros of the header it was built with. */
const char* constraint_version(void);

/* A new, empty assembly; NULL only when out of memory. */
constraint_assembly* constraint_assembly_create(void);
/* Frees the handle and everything it owns. Like free(): once per handle, after which
 * the handle must not be used again (destroying it twice is undefined behaviour).
 * NULL is allowed and does nothing. */
void constraint_assembly_destroy(constraint_assembly* assembly);
/* The message of the last call on this handle that failed, or "" after a success.
 * Valid until the next call on the handle. */
const char* constraint_last_error(const constraint_assembly* assembly);
/* A one-line description of the last solve, drag or diagnosis ("" before any). */
const char* constraint_last_message(const constraint_assembly* assembly);

/* Replaces the assembly by the one in a mechanism file (assembly form, JSON), with its
 * options (sigma, rho, max_boxes, max_memory_bytes, time_limit_s, strategy), which
 * replace those set before; the progress callback stays. */
constraint_status constraint_load_file(constraint_assembly* assembly, const char* path);
/* Adds a body; fixed != 0 makes it part of the ground. */
constraint_status constraint_add_body(constraint_assembly* assembly, const char* name, int fixed);
/* Adds a joint of type "revolute", "prismatic", "cylindrical", "spherical", "universal",
 * "planar" or "fixed" between frame_a on body_a and frame_b on body_b (NULL frames are
 * the bodies' own). Checked when the assembly is solved. */
constraint_status constraint_add_joint(constraint_assembly* assembly, const char* name,
                                       const char* type, const char* body_a,
                                       const constraint_frame* frame_a, const char* body_b,
                                       const constraint_frame* frame_b);
/* Adds a coupling between two joint variables that is not a lower pair (README,
 * "Couplings"): q_b = ratio * q_a + offset, q_a variable `variable_a` of joint `joint_a`
 * and q_b variable `variable_b` of joint `joint_b`, each an index from 0 into its joint's
 * variables ("theta" then "d" for a cylindrical joint). kind is "gear", "belt" (angle to
 * angle), "rack_pinion" or "screw" (angle to length). offset NULL: the one the placement
 * shows when the assembly is solved. The joints, variables and ratio (finite, non-zero)
 * are checked when the assembly is solved, with a message naming the coupling and the
 * field ("coupling 'mesh': joint_b: no joint named 'x'"). */
constraint_status constraint_add_coupling(constraint_assembly* assembly, const char* name,
                                          const char* kind, const char* joint_a, int variable_a,
                                          const char* joint_b, int variable_b, double ratio,
                                          const double* offset);
/* Adds a geometric joint that is a chain of lower pairs (README, "Assembly form", the
 * table of compound joints): type is one of its names ("angle", "parallel",
 * "perpendicular", "distance", "constant_velocity", "rev_rev", ...) between frame_a on
 * body_a and frame_b on body_b (NULL frames are the bodies' own). parameter is the
 * type's number: the distance, the offset or the angle in radians (ignored by the types
 * that take none). The chain (its virtual bodies, lower pairs and couplings) is written
 * when the assembly is solved, from the placement then set (the branch of the shown
 * poses); its variables are named "<name>/I.theta"..., are not known to
 * constraint_set_value or constraint_set_range, and are read with
 * constraint_get_joint_value; its sliding variables range over ten times the assembly's
 * size (the largest frame origin or placed position). The type and the number are checked now ("compound joint
 * 'tilt': type: unknown type 'x'"), the frames and bodies when the assembly is solved. */
constraint_status constraint_add_compound_joint(constraint_assembly* assembly, const char* name,
                                                const char* type, const char* body_a,
                                                const constraint_frame* frame_a, const char* body_b,
                                                const constraint_frame* frame_b, double parameter);
/* Limits of a joint variable: finite, lo <= hi, and hi - lo finite too. */
constraint_status constraint_set_range(constraint_assembly* assembly, const char* variable,
                                       double lo, double hi);
/* Drives a joint variable at a value (a motor angle, a leg length). */
constraint_status constraint_set_value(constraint_assembly* assembly, const char* variable,
                                       double value);
/* Settings of the solves. Each setter checks its value and returns
 * CONSTRAINT_INVALID_ARGUMENT, with a message that names the setting, for one that is
 * out of range or not finite, and then changes nothing. A setting that is accepted
 * applies from the next solve; like an edit of the assembly it discards the modes of
 * the last solve (reading them is CONSTRAINT_BAD_STATE until the next solve). */

/* The search resolution sigma, > 0 (default 1e-4; the modes are refined beyond it
 * either way). */
constraint_status constraint_set_sigma(constraint_assembly* assembly, double sigma);
/* rho, in (0, 1) (default 0.5): box reduction repeats while a pass shrinks the box
 * volume to at most rho times its previous value. */
constraint_status constraint_set_rho(constraint_assembly* assembly, double rho);
/* Worker threads of the search, 1 to 1024 (default 1). */
constraint_status constraint_set_threads(constraint_assembly* assembly, int threads);
/* "auto" (default: the planner chooses which variables to eliminate) or "plain" (the
 * closure equations as they are). */
constraint_status constraint_set_strategy(constraint_assembly* assembly, const char* strategy);
/* Stop each search after this many processed boxes, >= 0 (default 0: no limit). */
constraint_status constraint_set_max_boxes(constraint_assembly* assembly, int64_t max_boxes);
/* Stop each search before its boxes take more than this many bytes, >= 0 (default
 * 1 GiB; 0: no limit). */
constraint_status constraint_set_max_memory(constraint_assembly* assembly, int64_t bytes);
/* Stop the searches of a solve (of each step of a drag) after this many seconds of
 * wall time, finite and >= 0 (default 0: no limit); the analysis comes on top. */
constraint_status constraint_set_time_limit(constraint_assembly* assembly, double seconds);
/* A solve stopped by max_boxes, max_memory or the time limit still returns CONSTRAINT_OK
 * with the modes it found; constraint_last_message() then says that it was cut short,
 * and "nothing assembles" is no longer a proof. */

/* How an assembly that moves is answered: a constraint_motion_modes value (default
 * CONSTRAINT_MOTION_AT_PLACEMENT; an int, so that any other value can be refused). With
 * CONSTRAINT_MOTION_WHOLE_SET each solution box of the motion is projected onto it, so
 * the modes are points along the whole motion, about sigma apart (a sigma of 1e-2
 * suits it), with any isolated modes beside it: at most 4096 modes, a larger motion
 * being sampled evenly. A drag follows the current branch either way. */
constraint_status constraint_set_motion_modes(constraint_assembly* assembly, int modes);

/* The independent parts of the last solve with CONSTRAINT_MOTION_AT_PLACEMENT (0 with
 * the other motion modes): sets of joints whose configurations do not depend on each
 * other's, each joint on no loop being a part of its own. */
constraint_status constraint_get_part_count(const constraint_assembly* assembly, int* count);
/* Part `part`'s degrees of freedom at the placement (-1: it cannot close), its number of
 * modes, and how many joints it has; any pointer may be NULL. */
constraint_status constraint_get_part(const constraint_assembly* assembly, int part,
                                      int* dimension, int* mode_count, int* joint_count);

/* Calls `callback(fraction, user)` during constraint_solve() and constraint_drag() with
 * the share done: non-decreasing, in [0, 1], and 1 when a solve completes (a search cut
 * short by a limit, or cancelled, does not reach 1) or a drag ends. It runs on a
 * solving thread (with threads > 1 not always the caller's), never on two at once, and
 * must not call into this handle except constraint_cancel(). NULL removes it. Unlike
 * the settings above it keeps the modes of the last solve. */
constraint_status constraint_set_progress_callback(constraint_assembly* assembly,
                                                   constraint_progress_callback callback,
                                                   void* user);
/* Stops the constraint_solve() or constraint_drag() running on the handle, from any
 * thread: it returns CONSTRAINT_CANCELLED promptly (its search stops before the next
 * box) and leaves the modes, the current configuration and the assembly as they were
 * before it. A cancel is never lost: made while no solve or drag runs (for example just
 * before one starts), it stops the next one, at once. Each cancel stops one solve or
 * drag, which lowers the flag as it decides how it ends; so a cancel that races with
 * the end of a solve may stop the next one instead, which then changes nothing either.
 * Safe while another thread uses the handle (but not with, or after,
 * constraint_assembly_destroy). Does not touch constraint_last_error(). Returns
 * CONSTRAINT_INVALID_ARGUMENT only for a NULL handle. */
constraint_status constraint_cancel(constraint_assembly* assembly);
/* The host's current pose of a body (default: identity); the modes are ordered by their
 * distance to these poses at the next solve. The body must have been added (or loaded):
 * CONSTRAINT_NOT_FOUND otherwise, and nothing changes. */
constraint_status constraint_set_placement(constraint_assembly* assembly, const char* body,
                                           const double pose[16]);

/* Finds every configuration; *mode_count receives the number of modes (isolated modes;
 * 1 for an assembly that moves: the placement projected onto its motion, or points
 * along it with CONSTRAINT_MOTION_WHOLE_SET; 0 when nothing assembles, which is then
 * proven unless the search was cut short). mode_count may be NULL. CONSTRAINT_CANCELLED
 * after constraint_cancel(): *mode_count is not written and nothing changes. */
constraint_status constraint_solve(constraint_assembly* assembly, int* mode_count);
/* -1: nothing assembles; 0: rigid; >= 1: the dimension of the motion. */
constraint_status constraint_get_dimension(const constraint_assembly* assembly, int* dimension);
/* Makes mode `mode` the current configuration. */
constraint_status constraint_select_mode(constraint_assembly* assembly, int mode);
/* The pose of a body in a mode (or -1: the current configuration). */
constraint_status constraint_get_pose(const constraint_assembly* assembly, int mode,
                                      const char* body, double pose[16]);
/* The value of a joint variable in a mode (or -1). */
constraint_status constraint_get_joint_value(const constraint_assembly* assembly, int mode,
                                             const char* variable, double* value);
/* Whether a mode is proven to exist (isolated modes are certified when proven). */
constraint_status constraint_get_certified(const constraint_assembly* assembly, int mode,
                                           int* certified);

/* Drives `variable` from its current value to `value` along the current branch, in
 * steps of at most 0.05 (radians or length units), each a solve. An angle turns at most
 * one full turn: a target more than 2*pi away is taken modulo 2*pi, the same way round,
 * and *reached then differs from `value` by whole turns. A target that is not finite,
 * or one that would take more than 10000 solves (a length about 500 units away or
 * more), is CONSTRAINT_INVALID_ARGUMENT; an unknown variable CONSTRAINT_NOT_FOUND;
 * before a solve CONSTRAINT_BAD_STATE; after constraint_cancel() CONSTRAINT_CANCELLED.
 * In each case the assembly does not move. */
constraint_status constraint_drag(constraint_assembly* assembly, const char* variable,
                                  double value, constraint_drag_outcome* outcome,
                                  double* reached);
/* Degrees of freedom left at the current configuration, and how many joints are
 * redundant (their constraints are implied by the others); either may be NULL. The
 * message names the moving and redundant joints. */
constraint_status constraint_diagnose(constraint_assembly* assembly, int* degrees_of_freedom,
                                      int* redundant_joints);

/* ---- Robot inverse kinematics (README, "Robot inverse kinematics") ----------------
 * An IK solver is planned once for an arm and then solves targets: every solution,
 * certified, within the arm's joint limits. A handle is not thread-safe; a batch runs
 * on its own threads. Targets are 4x4 rigid transforms, row-major (16 doubles each). */
typedef struct constraint_ik constraint_ik;

/* A solver for the arm of a mechanism file (a dh_chain; its own target is ignored).
 * Returns NULL only when out of memory; otherwise check constraint_ik_last_error(),
 * which is "" when the arm was read and planned (and every other call then fails with
 * CONSTRAINT_BAD_STATE if it was not). */
constraint_ik* constraint_ik_create(const char* path);
/* Frees the handle; NULL is allowed. Once per handle. */
void constraint_ik_destroy(constraint_ik* ik);
/* The message of the last call that failed, or "" after a success. */
const char* constraint_ik_last_error(const constraint_ik* ik);
/* Joint variables per solution (6 for a 6R arm), in the order of the arm's links. */
constraint_status constraint_ik_get_variable_count(const constraint_ik* ik, int* count);
/* Solves `count` targets (count >= 1) on `threads` threads (1 to 1024) and keeps their
 * results until the next solve; solution_counts[i] (an array of `count`, or NULL) gets
 * target i's number of solutions. A target that is not a rigid transform is
 * CONSTRAINT_INVALID_ARGUMENT naming it, and nothing is kept. */
constraint_status constraint_ik_solve(constraint_ik* ik, const double* targets, int count,
                                      int threads, int* solution_counts);
/* Of target `target` of the last solve: unreachable = 1 when it is proven out of reach
 * (the complete search left no box where a solution could be), complete = 1 when no
 * limit cut its search short; either may be NULL. */
constraint_status constraint_ik_get_reach(const constraint_ik* ik, int target, int* unreachable,
                                          int* complete);
/* Of target `target` of the last solve: the components of its solution set of dimension
 * 1 or more (a self-motion: the arm reaches it along a continuum of configurations, which
 * the solutions do not list). */
constraint_status constraint_ik_get_self_motion(const constraint_ik* ik, int target, int* components);
/* Solution `solution` of target `target`: its joint values (an array of the variable
 * count), whether it is certified and its closure residual (4x4 products); any output
 * may be NULL. */
constraint_status constraint_ik_get_solution(const constraint_ik* ik, int target, int solution,
                                             double* joints, int* certified, double* residual);

#ifdef __cplusplus
}
#endif

#endif /* CONSTRAINT_C_API_CONSTRAINT_C_H_ */
