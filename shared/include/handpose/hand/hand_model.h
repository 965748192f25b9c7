// The rigged hand: the WebXR hand mesh (loaded with assimp) with its joint chain
// rebuilt by name, a skinned forearm added at the wrist, the 21-DOF pose applied by
// linear blend skinning, and forward kinematics of the 25 mesh joints.
//
// Every position is in the *hand frame*, in metres: origin at the wrist joint of the
// rest pose; +Y from the wrist towards the middle finger's MCP; +X radial (towards
// the thumb side) for the right hand; +Z = X x Y, out of the palm. The left hand is
// the mirror image of the right (x -> -x), so for it +X is the little-finger side.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "handpose/hand/hand_pose.h"

namespace handpose {

inline constexpr int kNumMeshJoints = 25;

// Names of the 25 mesh joints in WebXR Hand Input order; joint positions and
// every per-joint array use this order.
const std::array<const char*, kNumMeshJoints>& MeshJointNames();

enum class Handedness { kRight, kLeft };
const char* HandednessName(Handedness h);
// "right" or "left"; throws InputError naming `source` otherwise.
Handedness ParseHandedness(const std::string& name, const std::string& source);

// Size and proportions of the "subject": the evaluation renders large and small
// hands from the one mesh with these.
struct HandShape {
  double scale = 1.0;             // uniform, hand and forearm
  double finger_length = 1.0;     // phalanges and thumb metacarpal, along each bone
  double finger_thickness = 1.0;  // phalanges and thumb metacarpal, across each bone
  double palm_breadth = 1.0;      // wrist and finger metacarpals, along the radial axis
  void Check() const;             // throws InputError on a non-positive or absurd factor
  std::string ToJson() const;     // as stored in databases
  static HandShape FromJson(const std::string& json, const std::string& source);
};

// A posed skin, ready to draw: vertices and normals in the hand frame.
struct PosedMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<uint32_t> indices;  // triangles, counter-clockwise seen from outside
  size_t hand_index_count = 0;    // indices[0, hand_index_count) are the hand, the rest the forearm
};

class HandModel {
 public:
  // Loads a right-hand glTF/GLB with the 25 WebXR joints. Throws InputError naming
  // the file when it is missing, unreadable, has no skinned mesh or lacks a joint.
  static HandModel Load(const std::string& mesh_path, const HandShape& shape = {});

  // The posed skin of hand and forearm. `out` is reused to avoid allocations.
  void Pose(const HandPose& pose, Handedness hand, PosedMesh* out) const;
  // Pose()'s positions of `vertices` alone, the same bits, written into `out`
  // (a mesh Pose() made for this model); the rest of it is left as it is.
  // With VerticesMovedBy, what a fit redoes when a move turns part of the hand.
  void PosePositions(const HandPose& pose, Handedness hand, const std::vector<uint32_t>& vertices,
                     PosedMesh* out) const;

  // Forward kinematics: the 25 mesh joints (MeshJointNames() order), hand frame.
  std::array<Eigen::Vector3d, kNumMeshJoints> JointPositions(const HandPose& pose,
                                                             Handedness hand) const;

  // Per vertex of the posed mesh: whether DOF `dof` moves it (it is skinned to
  // a bone the DOF turns or to one of that bone's descendants). Vertices it
  // does not move stay where they are, bit for bit, whatever the DOF's angle.
  std::vector<bool> VerticesMovedBy(Dof dof) const;

  const HandShape& shape() const { return shape_; }
  // FNV-1a 64 of the mesh file bytes, hex: identifies the mesh a database was built from.
  const std::string& mesh_digest() const { return mesh_digest_; }
  size_t num_vertices() const { return bind_positions_.size(); }
  // The rest pose's vertices (hand frame, unscaled), in the posed mesh's order:
  // the hand's, then the forearm tube's (along -Y from the wrist).
  const std::vector<Eigen::Vector3f>& rest_positions() const { return bind_positions_; }
  size_t num_triangles() const { return indices_.size() / 3; }
  // Length of the forearm from the wrist joint to the elbow end, metres (unscaled).
  static constexpr double kForearmLength = 0.25;

 private:
  struct Drive {
    int dof;
    Eigen::Vector3d axis;  // unit, in the bone's local frame
    double factor;         // angle = factor * pose angle
  };
  struct Bone {
    int parent = -1;                 // index into bones_, -1 for the root
    Eigen::Isometry3d local_bind;    // rest transform relative to the parent (shape applied)
    Eigen::Matrix3d shape_scale;     // bone-local scaling of the skin (HandShape)
    Eigen::Isometry3d inverse_bind;  // hand frame -> bone local, rest pose, before shape
    std::vector<Drive> drives;       // applied in order: R = R(d0) * R(d1) * ...
  };
  static constexpr int kForearmBone = kNumMeshJoints;  // bones_[0..24] are mesh joints
  struct Builder;                                      // the steps of Load (hand_model.cc)
  friend struct Builder;

  std::vector<Eigen::Isometry3d> PosedGlobals(const HandPose& pose) const;
  // Per bone: hand frame at rest -> posed, shape and scale applied (what skinning blends).
  std::vector<Eigen::Matrix<float, 3, 4>> SkinMatrices(const HandPose& pose) const;
  // Vertex v's blend of `skin`.
  Eigen::Matrix<float, 3, 4> BlendedSkin(size_t v,
                                         const std::vector<Eigen::Matrix<float, 3, 4>>& skin) const;
  // Vertex v's position under its blend `m`, mirrored for a left hand.
  Eigen::Vector3f SkinnedPosition(size_t v, const Eigen::Matrix<float, 3, 4>& m,
                                  Handedness hand) const;

  HandShape shape_;
  std::string mesh_digest_;
  std::vector<Bone> bones_;  // parents before children
  std::vector<int> order_;   // bone evaluation order, parents first
  std::vector<Eigen::Vector3f> bind_positions_;
  std::vector<Eigen::Vector3f> bind_normals_;
  std::vector<std::array<uint8_t, 4>> influence_bones_;
  std::vector<std::array<float, 4>> influence_weights_;
  std::vector<uint32_t> indices_;
  size_t hand_index_count_ = 0;
};

}  // namespace handpose
