#include "handpose/hand/hand_model.h"

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <nlohmann/json.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>

#include "handpose/core/error.h"
#include "handpose/core/fnv1a.h"

namespace handpose {
namespace {

constexpr double kPi = 3.14159265358979323846;

// WebXR order; the parent of each joint, by name, rebuilt from the naming scheme
// because in the file all 25 joints hang directly under one Armature node.
constexpr std::array<const char*, kNumMeshJoints> kJointNames = {
    "wrist",
    "thumb-metacarpal",
    "thumb-phalanx-proximal",
    "thumb-phalanx-distal",
    "thumb-tip",
    "index-finger-metacarpal",
    "index-finger-phalanx-proximal",
    "index-finger-phalanx-intermediate",
    "index-finger-phalanx-distal",
    "index-finger-tip",
    "middle-finger-metacarpal",
    "middle-finger-phalanx-proximal",
    "middle-finger-phalanx-intermediate",
    "middle-finger-phalanx-distal",
    "middle-finger-tip",
    "ring-finger-metacarpal",
    "ring-finger-phalanx-proximal",
    "ring-finger-phalanx-intermediate",
    "ring-finger-phalanx-distal",
    "ring-finger-tip",
    "pinky-finger-metacarpal",
    "pinky-finger-phalanx-proximal",
    "pinky-finger-phalanx-intermediate",
    "pinky-finger-phalanx-distal",
    "pinky-finger-tip",
};
// Parent index per joint: the wrist hangs from the forearm bone (index 25).
constexpr std::array<int, kNumMeshJoints> kParents = {
    25, 0, 1, 2, 3, 0, 5, 6, 7, 8, 0, 10, 11, 12, 13, 0, 15, 16, 17, 18, 0, 20, 21, 22, 23};
// The first joint of each of the four fingers (its metacarpal).
constexpr std::array<int, 4> kFingerBase = {5, 10, 15, 20};

enum class Target { kPalmar, kRadial, kUlnar };

Eigen::Isometry3d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) e(r, c) = m[r][c];
  Eigen::Isometry3d iso;
  iso.matrix() = e;
  return iso;
}

Eigen::Isometry3d NodeGlobal(const aiNode* node) {
  Eigen::Isometry3d g = Eigen::Isometry3d::Identity();
  for (const aiNode* n = node; n != nullptr; n = n->mParent) g = ToEigen(n->mTransformation) * g;
  return g;
}

std::string Fnv1aHex(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return fmt::format("fnv1a64:{:016x}", Fnv1a64(bytes));
}

const aiMesh* FindSkinnedMesh(const aiScene* scene) {
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    if (scene->mMeshes[i]->HasBones()) return scene->mMeshes[i];
  }
  return nullptr;
}

}  // namespace

const std::array<const char*, kNumMeshJoints>& MeshJointNames() { return kJointNames; }

const char* HandednessName(Handedness h) { return h == Handedness::kRight ? "right" : "left"; }

Handedness ParseHandedness(const std::string& name, const std::string& source) {
  if (name == "right") return Handedness::kRight;
  if (name == "left") return Handedness::kLeft;
  throw InputError(source, fmt::format("'{}' is neither 'right' nor 'left'", name));
}

void HandShape::Check() const {
  const auto check = [](double v, const char* name) {
    if (!(v >= 0.5 && v <= 2.0)) {
      throw InputError("hand shape", fmt::format("{} = {} is outside [0.5, 2]", name, v));
    }
  };
  check(scale, "scale");
  check(finger_length, "finger_length");
  check(finger_thickness, "finger_thickness");
  check(palm_breadth, "palm_breadth");
}

std::string HandShape::ToJson() const {
  nlohmann::ordered_json j;
  j["scale"] = scale;
  j["finger_length"] = finger_length;
  j["finger_thickness"] = finger_thickness;
  j["palm_breadth"] = palm_breadth;
  return j.dump();
}

HandShape HandShape::FromJson(const std::string& json, const std::string& source) {
  HandShape s;
  try {
    const nlohmann::json j = nlohmann::json::parse(json);
    s.scale = j.at("scale");
    s.finger_length = j.at("finger_length");
    s.finger_thickness = j.at("finger_thickness");
    s.palm_breadth = j.at("palm_breadth");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, fmt::format("unreadable hand shape: {}", e.what()));
  }
  s.Check();
  return s;
}

// The steps of HandModel::Load, in order, and what they share.
struct HandModel::Builder {
  const std::string& mesh_path;
  const HandShape& shape;
  const aiScene* scene;
  const aiMesh* mesh;
  HandModel* model;
  std::array<Eigen::Isometry3d, kNumMeshJoints> scene_global;  // rest joints, scene frame
  std::map<std::string, int> joint_index;
  Eigen::Isometry3d hand_from_scene;
  std::vector<Eigen::Isometry3d> rest;     // rest bones in the hand frame; 25 is the forearm
  std::vector<Eigen::Vector3d> positions;  // the hand's rest vertices, hand frame
  std::array<Eigen::Vector3d, kNumMeshJoints + 1> bone_dir;  // hand frame, along each bone

  void ReadSkeleton();
  void FindHandFrame();
  void SkinVertices();
  void AddForearm();
  void MatchWinding();
  void MakeBones();
  void AddDrives();
};

void HandModel::Builder::ReadSkeleton() {
  // Joint nodes and their rest transforms in the scene frame.
  for (int j = 0; j < kNumMeshJoints; ++j) {
    const aiNode* node = scene->mRootNode->FindNode(kJointNames[j]);
    if (node == nullptr) {
      throw InputError(mesh_path, fmt::format("the skeleton has no joint '{}'", kJointNames[j]));
    }
    scene_global[j] = NodeGlobal(node);
    joint_index[kJointNames[j]] = j;
  }
}

void HandModel::Builder::FindHandFrame() {
  // The hand frame from the rest skeleton.
  const Eigen::Vector3d wrist = scene_global[0].translation();
  const Eigen::Vector3d middle_mcp = scene_global[11].translation();
  const Eigen::Vector3d radial = scene_global[6].translation() - scene_global[21].translation();
  const Eigen::Vector3d y = (middle_mcp - wrist).normalized();
  const Eigen::Vector3d x = (radial - radial.dot(y) * y).normalized();
  const Eigen::Vector3d z = x.cross(y);
  hand_from_scene = Eigen::Isometry3d::Identity();
  hand_from_scene.linear().row(0) = x;
  hand_from_scene.linear().row(1) = y;
  hand_from_scene.linear().row(2) = z;
  hand_from_scene.translation() = -(hand_from_scene.linear() * wrist);

  // Rest skeleton in the hand frame; bone 25 is the forearm, straight down -Y.
  rest.resize(kNumMeshJoints + 1);
  for (int j = 0; j < kNumMeshJoints; ++j) rest[j] = hand_from_scene * scene_global[j];
  rest[kForearmBone] = Eigen::Isometry3d(Eigen::Translation3d(0, -kForearmLength, 0));
}

void HandModel::Builder::SkinVertices() {
  // Skin: rest-pose vertices (skinned with the file's inverse bind matrices, which
  // is how glTF defines them) and up to 4 influences per vertex.
  const size_t nv = mesh->mNumVertices;
  std::vector<std::vector<std::pair<float, int>>> influences(nv);
  positions.assign(nv, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> normals(nv, Eigen::Vector3d::Zero());
  for (unsigned b = 0; b < mesh->mNumBones; ++b) {
    const aiBone* bone = mesh->mBones[b];
    const auto it = joint_index.find(bone->mName.C_Str());
    if (it == joint_index.end()) {
      throw InputError(
          mesh_path, fmt::format("the skin uses bone '{}', not a hand joint", bone->mName.C_Str()));
    }
    const Eigen::Isometry3d skin = scene_global[it->second] * ToEigen(bone->mOffsetMatrix);
    for (unsigned k = 0; k < bone->mNumWeights; ++k) {
      const aiVertexWeight& w = bone->mWeights[k];
      if (w.mVertexId >= nv || w.mWeight <= 0) continue;
      const aiVector3D& p = mesh->mVertices[w.mVertexId];
      positions[w.mVertexId] += w.mWeight * (skin * Eigen::Vector3d(p.x, p.y, p.z));
      if (mesh->HasNormals()) {
        const aiVector3D& n = mesh->mNormals[w.mVertexId];
        normals[w.mVertexId] += w.mWeight * (skin.linear() * Eigen::Vector3d(n.x, n.y, n.z));
      }
      influences[w.mVertexId].push_back({w.mWeight, it->second});
    }
  }
  for (size_t v = 0; v < nv; ++v) {
    auto& inf = influences[v];
    if (inf.empty()) throw InputError(mesh_path, fmt::format("vertex {} has no skin weight", v));
    float total = 0;
    for (const auto& [w, j] : inf) total += w;
    positions[v] = hand_from_scene * (positions[v] / total);
    normals[v] = (hand_from_scene.linear() * normals[v]).normalized();
    std::sort(inf.begin(), inf.end(), std::greater<>());
    inf.resize(std::min<size_t>(inf.size(), 4));
    float kept = 0;
    for (const auto& [w, j] : inf) kept += w;
    std::array<uint8_t, 4> ids{};
    std::array<float, 4> ws{};
    for (size_t k = 0; k < inf.size(); ++k) {
      ids[k] = static_cast<uint8_t>(inf[k].second);
      ws[k] = inf[k].first / kept;
    }
    model->bind_positions_.push_back(positions[v].cast<float>());
    model->bind_normals_.push_back(normals[v].cast<float>());
    model->influence_bones_.push_back(ids);
    model->influence_weights_.push_back(ws);
  }
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    if (mesh->mFaces[f].mNumIndices != 3) continue;
    for (int k = 0; k < 3; ++k) model->indices_.push_back(mesh->mFaces[f].mIndices[k]);
  }

  model->hand_index_count_ = model->indices_.size();
}

void HandModel::Builder::AddForearm() {
  // The forearm: an elliptic tube tapering from the mesh's wrist opening to an
  // elbow end about 1.45 times as wide (a real forearm: ~17 cm round at the wrist,
  // ~26 cm below the elbow), skinned to the forearm bone and blended into the
  // wrist bone over its first 3 cm so that wrist flexion bends it smoothly.
  {
    double y_end = 0;
    for (const auto& p : positions) y_end = std::min(y_end, p.y());
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const auto& p : positions) {
      if (p.y() > y_end + 0.01) continue;
      lo = lo.cwiseMin(Eigen::Vector2d(p.x(), p.z()));
      hi = hi.cwiseMax(Eigen::Vector2d(p.x(), p.z()));
    }
    const Eigen::Vector2d centre = 0.5 * (lo + hi);
    const Eigen::Vector2d half = 0.5 * (hi - lo);
    const double y_top = y_end + 0.012;  // starts inside the hand mesh: no visible seam
    const double y_bottom = -kForearmLength;
    constexpr int kRings = 14, kSegments = 24;
    const uint32_t first = static_cast<uint32_t>(model->bind_positions_.size());
    for (int r = 0; r < kRings; ++r) {
      const double t = static_cast<double>(r) / (kRings - 1);  // 0 at the wrist
      const double yy = y_top + t * (y_bottom - y_top);
      const double grow = 1.0 + 0.45 * t;
      const double wrist_weight = std::clamp((yy - (y_top - 0.03)) / 0.03, 0.0, 1.0);
      for (int s = 0; s < kSegments; ++s) {
        const double a = 2 * kPi * s / kSegments;
        const Eigen::Vector3d n(std::cos(a) / half.x(), 0, std::sin(a) / half.y());
        model->bind_positions_.push_back(
            Eigen::Vector3f(centre.x() + grow * half.x() * std::cos(a), yy,
                            centre.y() + grow * half.y() * std::sin(a)));
        model->bind_normals_.push_back(n.normalized().cast<float>());
        model->influence_bones_.push_back({0, static_cast<uint8_t>(kForearmBone), 0, 0});
        model->influence_weights_.push_back(
            {static_cast<float>(wrist_weight), static_cast<float>(1 - wrist_weight), 0, 0});
      }
    }
    // Side quads, wound counter-clockwise seen from outside (normals point out).
    for (int r = 0; r + 1 < kRings; ++r) {
      for (int s = 0; s < kSegments; ++s) {
        const uint32_t a = first + r * kSegments + s;
        const uint32_t b = first + r * kSegments + (s + 1) % kSegments;
        const uint32_t c = a + kSegments, d = b + kSegments;
        model->indices_.insert(model->indices_.end(), {a, b, c, b, d, c});
      }
    }
    // Elbow cap (a fan round the centre), so the tube is closed for back-face culling.
    const uint32_t cap = static_cast<uint32_t>(model->bind_positions_.size());
    model->bind_positions_.push_back(Eigen::Vector3f(centre.x(), y_bottom, centre.y()));
    model->bind_normals_.push_back(Eigen::Vector3f(0, -1, 0));
    model->influence_bones_.push_back({static_cast<uint8_t>(kForearmBone), 0, 0, 0});
    model->influence_weights_.push_back({1, 0, 0, 0});
    const uint32_t last_ring = first + (kRings - 1) * kSegments;
    for (int s = 0; s < kSegments; ++s) {
      const uint32_t a = last_ring + s, b = last_ring + (s + 1) % kSegments;
      model->indices_.insert(model->indices_.end(), {cap, a, b});
    }
  }
}

void HandModel::Builder::MatchWinding() {
  // Make the winding of the whole mesh agree with the tube's: counter-clockwise
  // seen from outside. The glTF mesh is consistent in itself, so one triangle's
  // normal against its vertex normals tells whether it must be flipped.
  {
    double agreement = 0;
    const size_t hand_triangles = mesh->mNumFaces;
    for (size_t t = 0; t < hand_triangles; ++t) {
      const auto& p = model->bind_positions_;
      const uint32_t* i = &model->indices_[3 * t];
      const Eigen::Vector3f n = (p[i[1]] - p[i[0]]).cross(p[i[2]] - p[i[0]]);
      agreement += n.dot(model->bind_normals_[i[0]] + model->bind_normals_[i[1]] +
                         model->bind_normals_[i[2]]);
    }
    if (agreement < 0) {
      for (size_t t = 0; t < hand_triangles; ++t)
        std::swap(model->indices_[3 * t + 1], model->indices_[3 * t + 2]);
    }
  }
}

void HandModel::Builder::MakeBones() {
  // Bones: rest transforms, shape scaling and drives.
  model->bones_.resize(kNumMeshJoints + 1);
  const Eigen::Vector3d hand_x(1, 0, 0), hand_z(0, 0, 1);
  for (int j = 0; j < kNumMeshJoints; ++j) {
    // A bone points at its child; a tip continues its parent's direction.
    const bool tip = std::string(kJointNames[j]).ends_with("-tip");
    const int from = tip ? kParents[j] : j;
    const int to = tip ? j : j + 1;
    bone_dir[j] = j == 0 ? Eigen::Vector3d(0, 1, 0)
                         : (rest[to].translation() - rest[from].translation()).normalized();
  }
  bone_dir[kForearmBone] = Eigen::Vector3d(0, 1, 0);
  for (int j = 0; j <= kNumMeshJoints; ++j) {
    Bone& bone = model->bones_[j];
    bone.parent = j < kNumMeshJoints ? kParents[j] : -1;
    bone.inverse_bind = rest[j].inverse();
    const Eigen::Matrix3d rot = rest[j].linear();
    const std::string name = j < kNumMeshJoints ? kJointNames[j] : "forearm";
    bone.shape_scale = Eigen::Matrix3d::Identity();
    const bool phalanx = name.find("phalanx") != std::string::npos || name.ends_with("-tip") ||
                         name == "thumb-metacarpal";
    if (phalanx) {
      const Eigen::Vector3d a = rot.transpose() * bone_dir[j];
      const Eigen::Matrix3d along = a * a.transpose();
      bone.shape_scale = shape.finger_length * along +
                         shape.finger_thickness * (Eigen::Matrix3d::Identity() - along);
    } else if (j == 0 || name.ends_with("-metacarpal")) {
      const Eigen::Vector3d e = rot.transpose() * hand_x;
      bone.shape_scale += (shape.palm_breadth - 1.0) * e * e.transpose();
    }
  }
  for (int j = 0; j <= kNumMeshJoints; ++j) {
    Bone& bone = model->bones_[j];
    bone.local_bind = bone.parent < 0 ? rest[j] : rest[bone.parent].inverse() * rest[j];
    if (bone.parent >= 0) {
      bone.local_bind.translation() =
          model->bones_[bone.parent].shape_scale * bone.local_bind.translation();
    }
  }
}

void HandModel::Builder::AddDrives() {
  const Eigen::Vector3d hand_x(1, 0, 0), hand_z(0, 0, 1);
  // Drives. A mesh axis (local X for flexion, local Y for abduction, as the WebXR
  // rig is built) gets the sign that moves the bone the way DofTable() says.
  const auto add = [&](int joint, Dof dof, const Eigen::Vector3d& local_axis, Target target,
                       double factor = 1.0) {
    const Eigen::Vector3d a = rest[joint].linear() * local_axis;
    const Eigen::Vector3d motion = a.cross(bone_dir[joint]);
    const Eigen::Vector3d want = target == Target::kPalmar   ? hand_z
                                 : target == Target::kRadial ? hand_x
                                                             : Eigen::Vector3d(-hand_x);
    const double sign = motion.dot(want) >= 0 ? 1.0 : -1.0;
    model->bones_[joint].drives.push_back({static_cast<int>(dof), sign * local_axis, factor});
  };
  const Eigen::Vector3d lx(1, 0, 0), ly(0, 1, 0);
  // Thumb: the CM joint (thumb-metacarpal) has three DOFs, abduction first.
  add(1, Dof::kThumbCmAbduction, ly, Target::kPalmar);
  add(1, Dof::kThumbCmFlexion, lx, Target::kUlnar);
  add(2, Dof::kThumbMcpFlexion, lx, Target::kPalmar);
  add(3, Dof::kThumbIpFlexion, lx, Target::kPalmar);
  {
    // Opposition: the metacarpal turns about its own axis so that the thumb's pad
    // (the side its MCP flexes towards) turns towards the palm normal.
    const Drive& mcp_flex = model->bones_[2].drives.back();
    const Eigen::Vector3d pad = (rest[2].linear() * mcp_flex.axis).cross(bone_dir[2]);
    const double sign = bone_dir[1].cross(pad).dot(hand_z) >= 0 ? 1.0 : -1.0;
    const Eigen::Vector3d axis = rest[1].linear().transpose() * bone_dir[1];
    model->bones_[1].drives.push_back({static_cast<int>(Dof::kThumbOpposition), sign * axis, 1.0});
  }
  // Fingers: spread then flexion at the MCP, flexion at the PIP, DIP = 2/3 PIP.
  const std::array<Dof, 4> mcp = {Dof::kIndexMcpFlexion, Dof::kMiddleMcpFlexion,
                                  Dof::kRingMcpFlexion, Dof::kLittleMcpFlexion};
  const std::array<Dof, 4> pip = {Dof::kIndexPipFlexion, Dof::kMiddlePipFlexion,
                                  Dof::kRingPipFlexion, Dof::kLittlePipFlexion};
  const std::array<Dof, 4> spread = {Dof::kIndexSpread, Dof::kMiddleSpread, Dof::kRingSpread,
                                     Dof::kLittleSpread};
  const std::array<Target, 4> spread_dir = {Target::kRadial, Target::kRadial, Target::kUlnar,
                                            Target::kUlnar};
  for (int f = 0; f < 4; ++f) {
    const int base = kFingerBase[f];
    add(base + 1, spread[f], ly, spread_dir[f]);
    add(base + 1, mcp[f], lx, Target::kPalmar);
    add(base + 2, pip[f], lx, Target::kPalmar);
    add(base + 3, pip[f], lx, Target::kPalmar, 2.0 / 3.0);
  }
  // Palm arch: the little metacarpal flexes, the ring metacarpal half as much.
  add(20, Dof::kPalmArch, lx, Target::kPalmar);
  add(15, Dof::kPalmArch, lx, Target::kPalmar, 0.5);
  // Wrist: deviation then flexion, about the hand frame's Z and X axes.
  const Eigen::Matrix3d wrist_rot = rest[0].linear();
  model->bones_[0].drives.push_back(
      {static_cast<int>(Dof::kWristDeviation), wrist_rot.transpose() * hand_z, 1.0});
  model->bones_[0].drives.push_back(
      {static_cast<int>(Dof::kWristFlexion), wrist_rot.transpose() * hand_x, 1.0});
  // Forearm rotation about the forearm's long axis, positive turning the palm
  // (+Z) towards the little-finger side (-X): a rotation about -Y.
  model->bones_[kForearmBone].drives.push_back(
      {static_cast<int>(Dof::kForearmRotation), Eigen::Vector3d(0, -1, 0), 1.0});

  model->order_.push_back(kForearmBone);
  for (int j = 0; j < kNumMeshJoints; ++j) model->order_.push_back(j);
}

HandModel HandModel::Load(const std::string& mesh_path, const HandShape& shape) {
  shape.Check();
  {
    std::ifstream probe(mesh_path, std::ios::binary);
    if (!probe) throw InputError(mesh_path, "cannot open the mesh file");
  }
  const aiScene* scene = aiImportFile(mesh_path.c_str(), aiProcess_Triangulate);
  if (scene == nullptr) {
    throw InputError(mesh_path, fmt::format("not a readable mesh ({})", aiGetErrorString()));
  }
  // Release the scene on every path out of here.
  std::unique_ptr<const aiScene, void (*)(const aiScene*)> guard(scene, aiReleaseImport);
  const aiMesh* mesh = FindSkinnedMesh(scene);
  if (mesh == nullptr) throw InputError(mesh_path, "the file has no skinned mesh");

  HandModel model;
  model.shape_ = shape;
  model.mesh_digest_ = Fnv1aHex(mesh_path);
  Builder build{mesh_path, shape, scene, mesh, &model, {}, {}, {}, {}, {}, {}};
  build.ReadSkeleton();
  build.FindHandFrame();
  build.SkinVertices();
  build.AddForearm();
  build.MatchWinding();
  build.MakeBones();
  build.AddDrives();
  return model;
}

std::vector<Eigen::Isometry3d> HandModel::PosedGlobals(const HandPose& pose) const {
  std::vector<Eigen::Isometry3d> global(bones_.size());
  for (int j : order_) {
    const Bone& bone = bones_[j];
    Eigen::Isometry3d local = bone.local_bind;
    for (const Drive& d : bone.drives) {
      const double angle = d.factor * pose.deg[d.dof] * kPi / 180.0;
      local.linear() = local.linear() * Eigen::AngleAxisd(angle, d.axis).toRotationMatrix();
    }
    global[j] = bone.parent < 0 ? local : global[bone.parent] * local;
  }
  return global;
}

std::vector<Eigen::Matrix<float, 3, 4>> HandModel::SkinMatrices(const HandPose& pose) const {
  const std::vector<Eigen::Isometry3d> global = PosedGlobals(pose);
  std::vector<Eigen::Matrix<float, 3, 4>> skin(bones_.size());
  for (size_t j = 0; j < bones_.size(); ++j) {
    Eigen::Affine3d m = global[j] * Eigen::Affine3d(bones_[j].shape_scale) * bones_[j].inverse_bind;
    m.matrix().topRows<3>() *= shape_.scale;
    skin[j] = m.matrix().topRows<3>().cast<float>();
  }
  return skin;
}

Eigen::Matrix<float, 3, 4> HandModel::BlendedSkin(
    size_t v, const std::vector<Eigen::Matrix<float, 3, 4>>& skin) const {
  Eigen::Matrix<float, 3, 4> m = influence_weights_[v][0] * skin[influence_bones_[v][0]];
  for (int k = 1; k < 4; ++k) {
    if (influence_weights_[v][k] == 0) break;
    m += influence_weights_[v][k] * skin[influence_bones_[v][k]];
  }
  return m;
}

Eigen::Vector3f HandModel::SkinnedPosition(size_t v, const Eigen::Matrix<float, 3, 4>& m,
                                           Handedness hand) const {
  Eigen::Vector3f p = m.leftCols<3>() * bind_positions_[v] + m.col(3);
  if (hand == Handedness::kLeft) p.x() = -p.x();
  return p;
}

void HandModel::Pose(const HandPose& pose, Handedness hand, PosedMesh* out) const {
  const std::vector<Eigen::Matrix<float, 3, 4>> skin = SkinMatrices(pose);
  const size_t nv = bind_positions_.size();
  out->positions.resize(nv);
  out->normals.resize(nv);
  const float mirror = hand == Handedness::kLeft ? -1.0f : 1.0f;
  for (size_t v = 0; v < nv; ++v) {
    const Eigen::Matrix<float, 3, 4> m = BlendedSkin(v, skin);
    Eigen::Vector3f n = (m.leftCols<3>() * bind_normals_[v]).normalized();
    n.x() *= mirror;
    out->positions[v] = SkinnedPosition(v, m, hand);
    out->normals[v] = n;
  }
  out->indices = indices_;
  out->hand_index_count = hand_index_count_;
  if (hand == Handedness::kLeft) {
    for (size_t t = 0; t + 2 < out->indices.size(); t += 3) {
      std::swap(out->indices[t + 1], out->indices[t + 2]);
    }
  }
}

void HandModel::PosePositions(const HandPose& pose, Handedness hand,
                              const std::vector<uint32_t>& vertices, PosedMesh* out) const {
  HANDPOSE_CHECK(out->positions.size() == bind_positions_.size());
  const std::vector<Eigen::Matrix<float, 3, 4>> skin = SkinMatrices(pose);
  for (const uint32_t v : vertices)
    out->positions[v] = SkinnedPosition(v, BlendedSkin(v, skin), hand);
}

std::vector<bool> HandModel::VerticesMovedBy(Dof dof) const {
  std::vector<bool> bone_moves(bones_.size(), false);
  for (const int j : order_) {  // parents first, so a parent's flag is final
    const Bone& b = bones_[j];
    bone_moves[j] = b.parent >= 0 && bone_moves[b.parent];
    for (const Drive& d : b.drives) bone_moves[j] = bone_moves[j] || d.dof == static_cast<int>(dof);
  }
  std::vector<bool> moved(bind_positions_.size(), false);
  for (size_t v = 0; v < moved.size(); ++v) {
    // As Pose() blends them: the first influence always, the others up to a zero weight.
    for (int k = 0; k < 4; ++k) {
      const float w = influence_weights_[v][k];
      if (k > 0 && w == 0) break;
      if (w != 0 && bone_moves[influence_bones_[v][k]]) moved[v] = true;
    }
  }
  return moved;
}

std::array<Eigen::Vector3d, kNumMeshJoints> HandModel::JointPositions(const HandPose& pose,
                                                                      Handedness hand) const {
  const std::vector<Eigen::Isometry3d> global = PosedGlobals(pose);
  std::array<Eigen::Vector3d, kNumMeshJoints> out;
  for (int j = 0; j < kNumMeshJoints; ++j) {
    out[j] = shape_.scale * global[j].translation();
    if (hand == Handedness::kLeft) out[j].x() = -out[j].x();
  }
  return out;
}

}  // namespace handpose
