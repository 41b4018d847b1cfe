// incise features: the feature matrix (render/feature_matrix.h) - every scene feature and
// the combinations each GL renderer refuses or draws with a warning, with the reason.
// `--markdown` prints the section docs/feature-matrix.md holds (a test keeps it current).
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "render/feature_matrix.h"

namespace incise::app {

void addFeaturesCommand(CLI::App& root) {
  CLI::App& cmd = addCommand(root, "features", "list the scene features and the combinations each renderer refuses");
  auto markdown = std::make_shared<bool>(false);
  cmd.add_flag("--markdown", *markdown, "print the tables as Markdown (the generated part of docs/feature-matrix.md)");
  onRun(cmd, [markdown] {
    if (*markdown) {
      std::cout << featureMatrixMarkdown();
      return 0;
    }
    std::cout << "Scene features:\n";
    for (const auto& f : sceneFeatures()) std::cout << "  " << f.name << " (" << f.field << "): " << f.values << "\n";
    std::cout << "\nCombinations (first match wins, per renderer):\n";
    for (const auto& r : featureRules())
      std::cout << "  " << enumName(r.renderer) << "  "
                << (r.kind == FeatureRule::Kind::Refusal ? "refused " : "warning ") << r.summary << " [" << r.fields
                << "]\n      " << r.reason << "\n";
    return 0;
  });
}

}  // namespace incise::app
