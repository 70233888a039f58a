#include <algorithm>
#include <cstdio>
#include <string>
#include <wallfollow/figures.hpp>

#include "plot.hpp"

namespace wallfollow {

using namespace plot;

namespace {

// A distinct colour per action: hue by turn (right blue, straight green, left orange), darker
// for faster.
Rgb ActionColor(int action) {
  constexpr Rgb kHue[] = {{31, 119, 180}, {44, 160, 44}, {255, 127, 14}};
  const int iv = action / 3, iw = action % 3;
  return Lerp(kWhite, kHue[iw], 0.35 + 0.325 * iv);
}

}  // namespace

void WriteQTableEvolutionFigure(const std::string& path, const std::vector<QSnapshot>& all,
                                const ActionSet& actions) {
  // At most 30 columns, evenly spaced, always including the last snapshot.
  std::vector<QSnapshot> cols;
  const size_t n = all.size(), keep = std::min<size_t>(n, 30);
  for (size_t k = 0; k < keep; ++k)
    cols.push_back(all[keep == 1 ? n - 1 : k * (n - 1) / (keep - 1)]);
  constexpr float kRow = 11, kLabel = 190, kTop = 70;
  const float cell_w =
      cols.empty() ? 20 : std::max(16.0f, 600.0f / static_cast<float>(cols.size()));
  const int width = static_cast<int>(kLabel + cell_w * std::max<size_t>(cols.size(), 1) + 250);
  const int height = static_cast<int>(kTop + kRow * kNumStates + 70);
  auto c = render::MakeCanvas(width, height);
  c->Clear(kWhite);
  const std::string title = "Greedy action per state during training";
  c->Text(width / 2.0f - render::TextWidth(title, kFont) / 2, 14, title, kFont, kBlack);
  c->Text(10, kTop - 22, "state: front/front_right/right/orientation", 1.3f, kAxis);
  constexpr const char* kBins = "CGF";
  constexpr const char* kOri[] = {"left", "algn", "right"};
  for (int s = 0; s < kNumStates; ++s) {
    char label[48];
    const StateBins b = BinsOf(s);
    std::snprintf(label, sizeof label, "%2d %c/%c/%c/%s", s, kBins[static_cast<int>(b.front)],
                  kBins[static_cast<int>(b.front_right)], kBins[static_cast<int>(b.right)],
                  kOri[static_cast<int>(b.orientation)]);
    c->Text(10, kTop + s * kRow + 1, label, 1.2f, kAxis);
  }
  for (size_t k = 0; k < cols.size(); ++k) {
    const float x = kLabel + k * cell_w;
    for (int s = 0; s < kNumStates; ++s) {
      const float y = kTop + s * kRow;
      const int a = cols[k].greedy[s];
      if (a < 0) {
        c->Rect(x, y, x + cell_w - 1, y + kRow - 1, {240, 240, 240});
        c->Lines({{x + 2, y + kRow - 3}, {x + cell_w - 3, y + 2}}, 1.0f, {200, 200, 200});
      } else {
        c->Rect(x, y, x + cell_w - 1, y + kRow - 1, ActionColor(a));
      }
    }
    const size_t every = std::max<size_t>(1, cols.size() / 8);
    const bool last = k + 1 == cols.size();
    if ((k % every == 0 && k + every / 2 + 1 < cols.size()) || last) {
      const std::string e = (cols[k].kept ? "kept " : "") + std::to_string(cols[k].episode);
      c->Text(x, kTop + kNumStates * kRow + 6, e, 1.3f, kAxis);
    }
  }
  const std::string xlabel = "episode";
  c->Text(kLabel + cell_w * cols.size() / 2 - render::TextWidth(xlabel, kFont) / 2,
          kTop + kNumStates * kRow + 30, xlabel, kFont, kAxis);
  // Legend of the nine (v, w) pairs and the unvisited mark.
  const float lx = kLabel + cell_w * cols.size() + 30;
  c->Text(lx, kTop, "action (v m/s, w rad/s)", 1.3f, kBlack);
  for (int a = 0; a < kNumActions; ++a) {
    const float y = kTop + 24 + a * 22;
    c->Rect(lx, y, lx + 18, y + 16, ActionColor(a));
    char label[48];
    std::snprintf(label, sizeof label, "%d: v %.1f, w %+.2f", a, actions.v(a), actions.w(a));
    c->Text(lx + 26, y + 2, label, 1.3f, kAxis);
  }
  const float uy = kTop + 24 + kNumActions * 22;
  c->Rect(lx, uy, lx + 18, uy + 16, {240, 240, 240});
  c->Text(lx + 26, uy + 2, "not visited yet", 1.3f, kAxis);
  // How to read the colours and the row labels.
  const char* kKey[] = {"colour: the turn w", "  blue right, green straight,",
                        "  orange left",      "shade: the speed v",
                        "  darker is faster", "",
                        "rows: sector bins",  "  C Close, G Good, F Far",
                        "orientation:",       "  left/algn/right biased"};
  for (size_t k = 0; k < std::size(kKey); ++k) {
    c->Text(lx, uy + 44 + static_cast<float>(k) * 18, kKey[k], 1.3f, kAxis);
  }
  Save(*c, path);
}

}  // namespace wallfollow
