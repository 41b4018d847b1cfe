#pragma once
// Is this a CT in Hounsfield units? From what the file says (DICOM Modality, a NIfTI
// description or intent name, NRRD sample units) and, when it says nothing, from the values:
// HU put air at -1000 and water at 0, so a CT shows a floor near -1000 (or a padding value
// below it) and bone above +150 that no MR or uint8 volume shows.
#include <string>

#include "io/volume.h"

namespace incise {

struct UnitEvidence {
  std::string modality;     // DICOM (0008,0060): "CT", "MR", ... ("" when unknown)
  std::string description;  // free text that may name the unit (NIfTI descrip, intent_name; NRRD units)
};

// Sets volume.unit = "HU" and volume.unitSource (why) when the evidence or the value range
// says CT in Hounsfield units; leaves an already-set unit alone. A named non-CT modality
// (MR, PT, ...) is never guessed into HU.
void recogniseHounsfield(Volume& volume, const UnitEvidence& evidence);

}  // namespace incise
