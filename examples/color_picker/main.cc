// color_picker — finds the object's colour range (object.hsv_low / hsv_high of sequence.yaml, or
// track_openni2's --hsv-low / --hsv-high) from a picture of it, with the library's picker
// (hotrack::pickHsvRange, hotrack/segmentation.h).
//
//   color_picker IMAGE|SEQUENCE_DIR [--frame N] [--at X,Y | --rect X,Y,W,H] [--box N]
//                [--mask OUT.png]
//
// IMAGE is a colour picture (PNG, JPEG); a sequence directory gives its color/ frame N
// (default 0), e.g. one recorded with openni2_record. With a display and neither --at nor
// --rect, a window shows the picture: click the object (a box of --box px around the click,
// default 9) or drag a rectangle over it; the range and, in a second window, the pixels it
// selects are shown after each pick; Enter, q or Esc ends and prints the last range. Without a
// display, --at or --rect says where the object is. --mask writes the picture with the pixels
// outside the range darkened, to check the range covers the object and little else.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <hotrack/frame.h>
#include <hotrack/segmentation.h>
#include <hotrack/sequence.h>

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "color_picker: %s\n", message.c_str());
  return 1;
}

hotrack::ColorImageView viewOf(const cv::Mat& bgr) {
  hotrack::ColorImageView v;
  v.data = bgr.data;
  v.width = bgr.cols;
  v.height = bgr.rows;
  v.stride_bytes = bgr.step;
  return v;
}

cv::Vec3b hsvAt(const cv::Mat& bgr, int x, int y) {
  cv::Mat one(1, 1, CV_8UC3, cv::Scalar(bgr.at<cv::Vec3b>(y, x)));
  cv::Mat hsv;
  cv::cvtColor(one, hsv, cv::COLOR_BGR2HSV);  // OpenCV's 8-bit HSV, as the library uses
  return hsv.at<cv::Vec3b>(0, 0);
}

// The picture with the pixels outside the range darkened; the count of those inside.
int maskPreview(const cv::Mat& bgr, const hotrack::HsvRange& range, cv::Mat* preview) {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  *preview = bgr * 0.25;
  int inside = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = hsv.at<cv::Vec3b>(y, x);
      if (range.contains(p[0], p[1], p[2])) {
        preview->at<cv::Vec3b>(y, x) = bgr.at<cv::Vec3b>(y, x);
        ++inside;
      }
    }
  }
  return inside;
}

struct Picker {
  cv::Mat image;
  int box = 9;
  std::optional<hotrack::HsvRange> range;
  cv::Point down{-1, -1};

  // Picks the range of `rect` (clipped to the picture) and prints it.
  bool pick(cv::Rect rect, const cv::Point& centre) {
    rect &= cv::Rect(0, 0, image.cols, image.rows);
    if (rect.empty()) {
      std::fprintf(stderr, "color_picker: the region is outside the %dx%d picture\n", image.cols,
                   image.rows);
      return false;
    }
    hotrack::PixelRect r{rect.x, rect.y, rect.width, rect.height};
    auto picked = hotrack::pickHsvRange(viewOf(image), r);
    if (!picked) {
      std::fprintf(stderr, "color_picker: %s\n", picked.status().toString().c_str());
      return false;
    }
    range = *picked;
    const int cx = std::clamp(centre.x, 0, image.cols - 1), cy = std::clamp(centre.y, 0, image.rows - 1);
    const cv::Vec3b p = hsvAt(image, cx, cy);
    std::printf("pixel (%d, %d): H %d S %d V %d; region %dx%d at (%d, %d)\n", cx, cy, p[0], p[1],
                p[2], rect.width, rect.height, rect.x, rect.y);
    print();
    return true;
  }
  void print() const {
    const hotrack::HsvRange& h = *range;
    std::printf("range: H %d..%d%s, S %d..%d, V %d..%d\n", h.h_low, h.h_high,
                h.h_low > h.h_high ? " (wraps through red)" : "", h.s_low, h.s_high, h.v_low,
                h.v_high);
    std::printf("  sequence.yaml, under object:  hsv_low: [ %d, %d, %d ]  hsv_high: [ %d, %d, %d ]\n",
                h.h_low, h.s_low, h.v_low, h.h_high, h.s_high, h.v_high);
    std::printf("  track_openni2 / openni2_record:  --hsv-low %d,%d,%d --hsv-high %d,%d,%d\n",
                h.h_low, h.s_low, h.v_low, h.h_high, h.s_high, h.v_high);
  }
};

// A range that takes in much of the picture picks the background along with the object: the
// tracker would take the table or a wall for the object (issue 21 defect 8: a pick that
// selected 86 % of the image said nothing).
constexpr double kWarnShare = 0.25;
void warnIfBroad(int inside, int total) {
  if (total > 0 && inside > kWarnShare * total) {
    std::fprintf(stderr,
                 "color_picker: warning: %.0f %% of the picture is in this range (more than "
                 "%.0f %%): it picks the background too; pick a smaller region of the object, or "
                 "one with a more distinct colour\n",
                 100.0 * inside / total, 100.0 * kWarnShare);
  }
}

void onMouse(int event, int x, int y, int, void* data) {
  Picker& p = *static_cast<Picker*>(data);
  if (event == cv::EVENT_LBUTTONDOWN) p.down = cv::Point(x, y);
  if (event != cv::EVENT_LBUTTONUP || p.down.x < 0) return;
  const cv::Point up(x, y);
  cv::Rect rect(p.down, up);
  if (rect.width < 3 || rect.height < 3)  // a click: a box around it
    rect = cv::Rect(x - p.box / 2, y - p.box / 2, p.box, p.box);
  if (p.pick(rect, (p.down + up) / 2)) {
    cv::Mat preview;
    const int inside = maskPreview(p.image, *p.range, &preview);
    std::printf("  %d of %d pixels in range\n", inside, p.image.cols * p.image.rows);
    warnIfBroad(inside, p.image.cols * p.image.rows);
    cv::imshow("color_picker: pixels in range", preview);
  }
  p.down = cv::Point(-1, -1);
}

bool parseInts(const std::string& text, int count, int* out) {
  std::size_t at = 0;
  for (int i = 0; i < count; ++i) {
    char* end = nullptr;
    const long v = std::strtol(text.c_str() + at, &end, 10);
    if (end == text.c_str() + at) return false;
    out[i] = int(v);
    at = std::size_t(end - text.c_str());
    if (i + 1 < count) {
      if (at >= text.size() || text[at] != ',') return false;
      ++at;
    }
  }
  return at == text.size();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Finds the object's colour range (HSV) from a picture of it: a colour picture, or "
               "a sequence directory's color/ frame."};
  std::string input, at_text, rect_text, mask_path;
  int frame = 0;
  Picker picker;
  app.add_option("input", input, "IMAGE (PNG, JPEG) or SEQUENCE_DIR")->required();
  app.add_option("--frame", frame, "The sequence's colour frame; >= 0, default 0")
      ->check(CLI::NonNegativeNumber);
  auto* at_option = app.add_option("--at", at_text, "X,Y: the object is around this pixel");
  app.add_option("--rect", rect_text, "X,Y,W,H: the object fills this rectangle")
      ->excludes(at_option);
  app.add_option("--box", picker.box, "Side of the box picked around --at or a click, px; 1 "
                                      "to 101, default 9")
      ->check(CLI::Range(1, 101));
  app.add_option("--mask", mask_path, "Write the picture with the pixels outside the range "
                                      "darkened to this PNG");
  CLI11_PARSE(app, argc, argv);
  std::optional<cv::Rect> rect;
  std::optional<cv::Point> at;
  int v[4];
  if (!at_text.empty()) {
    if (!parseInts(at_text, 2, v)) return fail("--at " + at_text + ": must be X,Y");
    at = cv::Point(v[0], v[1]);
  }
  if (!rect_text.empty()) {
    if (!parseInts(rect_text, 4, v) || v[2] <= 0 || v[3] <= 0)
      return fail("--rect " + rect_text + ": must be X,Y,W,H with W and H > 0");
    rect = cv::Rect(v[0], v[1], v[2], v[3]);
  }

  std::string path = input;
  std::error_code ec;
  if (std::filesystem::is_directory(input, ec)) path = hotrack::sequenceFramePath(input, "color", frame);
  picker.image = cv::imread(path, cv::IMREAD_COLOR);
  if (picker.image.empty()) return fail("cannot read a colour picture from " + path);
  std::printf("color_picker: %s, %dx%d\n", path.c_str(), picker.image.cols, picker.image.rows);

  if (at || rect) {
    const cv::Rect region = rect ? *rect
                                 : cv::Rect(at->x - picker.box / 2, at->y - picker.box / 2,
                                            picker.box, picker.box);
    const cv::Point centre = at ? *at : (region.tl() + region.br()) / 2;
    if (!picker.pick(region, centre)) return 1;
    cv::Mat preview;
    warnIfBroad(maskPreview(picker.image, *picker.range, &preview),
                picker.image.cols * picker.image.rows);
  } else {
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || display[0] == '\0')
      return fail("no display (DISPLAY is not set): say where the object is with --at X,Y or "
                  "--rect X,Y,W,H");
    cv::namedWindow("color_picker");
    cv::setMouseCallback("color_picker", onMouse, &picker);
    cv::imshow("color_picker", picker.image);
    std::printf("click the object, or drag a rectangle over it; Enter, q or Esc to finish\n");
    while (true) {
      const int key = cv::waitKey(50);
      if (key == 13 || key == 10 || key == 'q' || key == 27) break;
      if (cv::getWindowProperty("color_picker", cv::WND_PROP_VISIBLE) < 1) break;
    }
    cv::destroyAllWindows();
    if (!picker.range) return fail("nothing was picked");
    std::printf("last pick:\n");
    picker.print();
  }
  if (!mask_path.empty()) {
    cv::Mat preview;
    const int inside = maskPreview(picker.image, *picker.range, &preview);
    if (!cv::imwrite(mask_path, preview)) return fail("cannot write " + mask_path);
    std::printf("mask: %d of %d pixels in range -> %s\n", inside,
                picker.image.cols * picker.image.rows, mask_path.c_str());
    warnIfBroad(inside, picker.image.cols * picker.image.rows);
  }
  return 0;
}
