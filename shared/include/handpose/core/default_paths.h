// Where the bundled models are (mesh, rigs, grids, robots, the demo clip), in
// this order: the folder named by HANDPOSE_MODELS; the installed models beside
// the running program (<prefix>/share/handpose/models when it runs from
// <prefix>/bin); the source tree's models/ folder it was built from.
#pragma once

#include <string>

namespace handpose {

std::string ModelsDir();
std::string DefaultMeshPath();     // <models>/webxr-generic-hand/right.glb
std::string DefaultRigPath();      // <models>/rigs/default.yaml
std::string DefaultMappingPath();  // <models>/robots/bh8_fingertip.yaml

}  // namespace handpose
