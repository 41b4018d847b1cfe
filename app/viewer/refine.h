#pragma once
// Progressive refinement of the 3D view (GL-free): the full-quality frame is ray-cast in
// horizontal bands, one band between two polls of the window's input, so input is handled
// while the frame is in progress and an edit cancels it. Each band's height follows the
// cost of the rows cast so far, aiming at `budgetMs` of ray casting per band.
//
//   BandSchedule bands(height, 40.0);
//   while (!bands.done()) {
//     const Band b = bands.next();
//     ... renderer.castTile(0, b.row, width, b.rows) ...
//     bands.finished(b, measuredMs);
//     ... poll input; an edit abandons the schedule ...
//   }
namespace incise::viewer {

struct Band {
  int row = 0;   // first image row (0 at the top)
  int rows = 0;  // how many
};

class BandSchedule {
 public:
  // The first band has `firstRows` rows (its cost is not known yet).
  BandSchedule(int height, double budgetMs, int firstRows = 8);
  bool done() const { return row_ >= height_; }
  int rowsDone() const { return row_; }
  int height() const { return height_; }
  int bands() const { return bands_; }
  // The next band (rows 0 when done).
  Band next() const;
  // Band `b` (the one next() gave) took `ms`; the next band's height is `budgetMs` over
  // the last band's cost per row, in whole blocks of kRowBlock rows (at least one block)
  // and at most four times the last.
  void finished(const Band& b, double ms);
  static constexpr int kRowBlock = 4;

 private:
  int height_ = 0, row_ = 0, rows_ = 8, bands_ = 0;
  double budgetMs_ = 40.0;
};

}  // namespace incise::viewer
