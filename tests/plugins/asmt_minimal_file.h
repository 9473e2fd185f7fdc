#ifndef CONSTRAINT_TESTS_PLUGINS_ASMT_MINIMAL_FILE_H_
#define CONSTRAINT_TESTS_PLUGINS_ASMT_MINIMAL_FILE_H_

// The smallest .asmt text the reader takes, for tests that vary one joint or motion.

#include <sstream>
#include <string>

#include <Eigen/Geometry>

namespace constraint::testing {

// A minimal file: a ground marker at the origin and one part whose marker is its own
// frame, the part at `position` ("x\ty\tz") turned by `rotation`, joined by one joint of
// `type` (with `fields`: extra lines under the joint) and `motions` (lines under Motions).
inline std::string MinimalFile(const std::string& type, const std::string& position,
                        const Eigen::Matrix3d& rotation, const std::string& fields = "",
                        const std::string& motions = "") {
  std::ostringstream rows;
  rows.precision(17);
  for (int i = 0; i < 3; ++i) {
    rows << "\t\t\t\t" << rotation(i, 0) << "\t" << rotation(i, 1) << "\t" << rotation(i, 2)
         << "\n";
  }
  return "OndselSolver\nAssembly\n\tNotes\n\t\t(Text string: '')\n\tName\n\t\tA\n"
         "\tPosition3D\n\t\t0\t0\t0\n\tRotationMatrix\n\t\t1\t0\t0\n\t\t0\t1\t0\n\t\t0\t0\t1\n"
         "\tRefPoints\n\t\tRefPoint\n\t\t\tPosition3D\n\t\t\t\t0\t0\t0\n\t\t\tRotationMatrix\n"
         "\t\t\t\t1\t0\t0\n\t\t\t\t0\t1\t0\n\t\t\t\t0\t0\t1\n\t\t\tMarkers\n\t\t\t\tMarker\n"
         "\t\t\t\t\tName\n\t\t\t\t\t\tM\n\t\t\t\t\tPosition3D\n\t\t\t\t\t\t0\t0\t0\n"
         "\t\t\t\t\tRotationMatrix\n\t\t\t\t\t\t1\t0\t0\n\t\t\t\t\t\t0\t1\t0\n\t\t\t\t\t\t0\t0\t1\n"
         "\tParts\n\t\tPart\n\t\t\tName\n\t\t\t\tP\n\t\t\tPosition3D\n\t\t\t\t" +
         position + "\n\t\t\tRotationMatrix\n" + rows.str() +
         "\t\t\tRefPoints\n\t\t\t\tRefPoint\n\t\t\t\t\tPosition3D\n\t\t\t\t\t\t0\t0\t0\n"
         "\t\t\t\t\tRotationMatrix\n\t\t\t\t\t\t1\t0\t0\n\t\t\t\t\t\t0\t1\t0\n\t\t\t\t\t\t0\t0\t1\n"
         "\t\t\t\t\tMarkers\n\t\t\t\t\t\tMarker\n\t\t\t\t\t\t\tName\n\t\t\t\t\t\t\t\tM\n"
         "\t\t\t\t\t\t\tPosition3D\n\t\t\t\t\t\t\t\t0\t0\t0\n\t\t\t\t\t\t\tRotationMatrix\n"
         "\t\t\t\t\t\t\t\t1\t0\t0\n\t\t\t\t\t\t\t\t0\t1\t0\n\t\t\t\t\t\t\t\t0\t0\t1\n"
         "\tKinematicIJs\n\tConstraintSets\n\t\tJoints\n\t\t\t" +
         type +
         "\n\t\t\t\tName\n"
         "\t\t\t\t\tJ\n\t\t\t\tMarkerI\n\t\t\t\t\t/A/M\n\t\t\t\tMarkerJ\n\t\t\t\t\t/A/P/M\n" +
         fields + "\t\tMotions\n" + motions +
         "\t\tGeneralConstraintSets\n\tForceTorques\n\tConstantGravity\n\t\t0\t0\t0\n"
         "\tSimulationParameters\n\t\ttstart\n\t\t\t0."
         "5\n\tAnimationParameters\n\t\tnframe\n\t\t\t1\n";
}

inline Eigen::Matrix3d Turn(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_PLUGINS_ASMT_MINIMAL_FILE_H_
