#pragma once
// Progressive refinement of the 3D view (GL-free): the full-quality frame is ray-cast in
// horizontal bands, one band between two polls of the window's input, so input is handled
// while the frame is in progress and an edit cancels it. Each band's height follows the
// cost of the rows cast so far, aiming at `budgetMs` of ray casting per band.
//
// The cost of a row is far from uniform (rows above and below the body cost next to
// nothing, rows through it a hundred times more): a schedule that only extrapolates the
// last band grows through the empty rows and then casts a band of hundreds of ms where the
// body starts (460 ms on the CT of bench/bench_viewer.cpp). Given row weights (the
// preview's coverage: rowWeightsFromPreview), bands are sized by the predicted cost
// instead, the ms per unit of weight learnt from the bands cast (and carried from the last
// frame), so a band stays near its budget wherever it falls.
//
//   BandSchedule bands(height, 40.0, rowWeightsFromPreview(preview, height, bg), lastMsPerWeight);
//   while (!bands.done()) {
//     const Band b = bands.next();
//     ... renderer.castTile(0, b.row, width, b.rows) ...
//     bands.finished(b, measuredMs);
//     ... poll input; an edit abandons the schedule ...
//   }
#include <vector>

#include <glm/glm.hpp>

#include "io/image_write.h"

namespace incise::viewer {

// The refinement starts this long after the last edit (a drag that pauses counts as
// stopped) and casts bands of about this many ms between two input polls.
constexpr double kSettleSeconds = 0.1;
constexpr double kBandBudgetMs = 40.0;

struct Band {
  int row = 0;   // first image row (0 at the top)
  int rows = 0;  // how many
};

class BandSchedule {
 public:
  // The first band has `firstRows` rows (its cost is not known yet).
  BandSchedule(int height, double budgetMs, int firstRows = 8);
  // Bands sized by the predicted cost: `rowWeights` (one per row, relative cost) times the
  // ms per unit of weight, `msPerWeight` at first (0: unknown, the first band has 8 rows),
  // then learnt from the bands cast (each band's measure weighs half). At least one block
  // of kRowBlock rows a band.
  BandSchedule(int height, double budgetMs, std::vector<double> rowWeights, double msPerWeight);
  bool done() const { return row_ >= height_; }
  int rowsDone() const { return row_; }
  int height() const { return height_; }
  int bands() const { return bands_; }
  // The next band (rows 0 when done).
  Band next() const;
  // Band `b` (the one next() gave) took `ms`. Without row weights the next band's height
  // is `budgetMs` over the last band's cost per row, in whole blocks of kRowBlock rows (at
  // least one block) and at most four times the last; with them, the rows whose predicted
  // cost fits the budget.
  void finished(const Band& b, double ms);
  // The learnt ms per unit of row weight (0 before the first band): the next frame's prior.
  double msPerWeight() const { return msPerWeight_; }
  static constexpr int kRowBlock = 4;

 private:
  void plan();  // rows_ from the weights
  int height_ = 0, row_ = 0, rows_ = 8, bands_ = 0;
  double budgetMs_ = 40.0;
  std::vector<double> weights_;
  double msPerWeight_ = 0.0;
};

// Relative row costs of a full-quality frame `height` rows high, from the preview image
// drawn at the same camera (any size, row 0 at the top): 0.01 (a ray through empty space
// or missing the volume) plus the fraction of the preview row's pixels that differ from
// the `background` colour (a ray that met something) - the rows' share of the work.
std::vector<double> rowWeightsFromPreview(const ImageRGBA& preview, int height, const glm::dvec3& background);

}  // namespace incise::viewer
