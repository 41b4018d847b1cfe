#pragma once
// NIfTI-1/-2 (.nii, .nii.gz): volumes and label maps, read through VTK's reader and
// converted from the file's RAS+ to the project's LPS patient frame here, nowhere else.
//
// Which orientation wins: the sform (when sform_code > 0) over the qform. The sform is
// the affine the producing tool wrote for the voxel-to-scanner (or aligned) mapping and
// is what nibabel, dcm2niix and TotalSegmentator read and write; the qform is a
// quaternion that can only hold a rotation, so where the two disagree it is the lossy
// copy. A sform with shear cannot be a Grid (orthonormal directions): then the qform is
// used (reported), and with no qform the file is refused. With neither code set the
// NIfTI "method 1" applies: pixdim scaling only, RAS axes (reported).
#include <filesystem>

#include "io/load.h"

namespace incise {

Volume readNiftiVolume(const std::filesystem::path& path, const LoadOptions& options);
LabelMap readNiftiLabels(const std::filesystem::path& path, const LoadOptions& options);
// True when the file declares itself a label map: intent NIFTI_INTENT_LABEL, an embedded
// label table, or a sidecar label table next to it (and an integer data type).
bool niftiLooksLikeLabels(const std::filesystem::path& path);

}  // namespace incise
