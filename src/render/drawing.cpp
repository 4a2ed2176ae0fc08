#include "dqm/render/drawing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace dqm::render {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
/// Cap height of Hershey simplex at scale 1 (cv::getTextSize("H", simplex, 1, 1) = 22 px).
constexpr double kHersheyCap = 22.0;
/// SVG font-size for a cap height: sans-serif capitals are about 0.72 em tall.
constexpr double kCapPerEm = 0.72;

cv::Scalar bgr(Rgb c) {
  return cv::Scalar(c.b, c.g, c.r);
}
cv::Point pt(const Point2d& p) {
  return {static_cast<int>(std::lround(p[0])), static_cast<int>(std::lround(p[1]))};
}
int thick(double w) {
  return std::max(1, static_cast<int>(std::lround(w)));
}

void dashedSegments(cv::Mat& img, const std::vector<Point2d>& pts, Rgb c, int t) {
  double phase = 0;  // 10 px drawn, 6 px skipped, measured along the polyline
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const cv::Point2d a(pts[i][0], pts[i][1]), b(pts[i + 1][0], pts[i + 1][1]);
    const double len = cv::norm(b - a);
    double at = 0;
    while (at < len) {
      const double inPeriod = std::fmod(phase + at, 16.0);
      const double piece = std::min(len - at, inPeriod < 10 ? 10 - inPeriod : 16 - inPeriod);
      if (inPeriod < 10) {
        const cv::Point2d p0 = a + (b - a) * (at / len), p1 = a + (b - a) * ((at + piece) / len);
        cv::line(img, cv::Point(p0), cv::Point(p1), bgr(c), t, cv::LINE_AA);
      }
      at += piece;
    }
    phase += len;
  }
}

void drawText(cv::Mat& img, const DrawItem& it) {
  const double scale = it.size / kHersheyCap;
  const int t = it.bold ? std::max(2, thick(scale * 2)) : thick(scale * 1.4);
  int base = 0;
  const cv::Size sz = cv::getTextSize(it.text, kFont, scale, t, &base);
  const double shift = it.anchor == Anchor::kMiddle ? sz.width / 2.0
                       : it.anchor == Anchor::kEnd  ? sz.width
                                                   : 0.0;
  if (!it.vertical) {
    cv::putText(img, it.text, pt({it.points[0][0] - shift, it.points[0][1]}), kFont, scale,
                bgr(it.color), t, cv::LINE_AA);
    return;
  }
  // Rotated text: drawn on a mask strip, turned 90 degrees counter-clockwise and blended in, so
  // what is under it stays. The strip's baseline point maps to it.points[0].
  cv::Mat mask(sz.height + base + 4, sz.width + 4, CV_8UC1, cv::Scalar(0));
  cv::putText(mask, it.text, {2, sz.height + 2}, kFont, scale, cv::Scalar(255), t, cv::LINE_AA);
  cv::Mat rot;
  cv::rotate(mask, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
  // After the rotation the strip's (x, y) lands at (y, W - 1 - x): baseline y = sz.height + 2.
  const int x0 = static_cast<int>(std::lround(it.points[0][0])) - (sz.height + 2);
  const int y0 = static_cast<int>(std::lround(it.points[0][1] + shift)) - (mask.cols - 1 - 2);
  for (int y = 0; y < rot.rows; ++y)
    for (int x = 0; x < rot.cols; ++x) {
      const int X = x0 + x, Y = y0 + y;
      if (X < 0 || Y < 0 || X >= img.cols || Y >= img.rows) continue;
      const double a = rot.at<std::uint8_t>(y, x) / 255.0;
      if (a <= 0) continue;
      auto& p = img.at<cv::Vec3b>(Y, X);
      const double c[3] = {double(it.color.b), double(it.color.g), double(it.color.r)};
      for (int k = 0; k < 3; ++k)
        p[k] = static_cast<std::uint8_t>(std::lround(p[k] * (1 - a) + c[k] * a));
    }
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.2f", std::abs(v) < 0.005 ? 0.0 : v);
  return buf;
}
std::string hex(Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}
std::string escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // XML 1.0 forbids most control characters.
        if (static_cast<unsigned char>(ch) >= 0x20 || ch == '\t') out += ch;
    }
  }
  return out;
}
std::string pointsAttr(const std::vector<Point2d>& pts) {
  std::string s;
  for (const auto& p : pts) s += (s.empty() ? "" : " ") + num(p[0]) + "," + num(p[1]);
  return s;
}

}  // namespace

void Drawing::line(Point2d a, Point2d b, Rgb c, double w, bool dashed) {
  polyline({a, b}, c, w, dashed);
}

void Drawing::polyline(std::vector<Point2d> pts, Rgb c, double w, bool dashed) {
  DrawItem it;
  it.kind = DrawItem::Kind::kPolyline;
  it.points = std::move(pts);
  it.color = c;
  it.width = w;
  it.dashed = dashed;
  items.push_back(std::move(it));
}

void Drawing::rect(Point2d a, Point2d b, Rgb c, bool filled, double w) {
  DrawItem it;
  it.kind = DrawItem::Kind::kRect;
  it.points = {a, b};
  it.color = c;
  it.filled = filled;
  it.width = w;
  items.push_back(std::move(it));
}

void Drawing::circle(Point2d c, double r, Rgb col, bool filled) {
  DrawItem it;
  it.kind = DrawItem::Kind::kCircle;
  it.points = {c};
  it.width = r;
  it.color = col;
  it.filled = filled;
  items.push_back(std::move(it));
}

void Drawing::polygon(std::vector<Point2d> pts, Rgb c) {
  DrawItem it;
  it.kind = DrawItem::Kind::kPolygon;
  it.points = std::move(pts);
  it.color = c;
  it.filled = true;
  items.push_back(std::move(it));
}

void Drawing::text(Point2d at, std::string s, double size, Rgb c, Anchor a, bool bold,
                   bool vertical) {
  DrawItem it;
  it.kind = DrawItem::Kind::kText;
  it.points = {at};
  it.text = std::move(s);
  it.size = size;
  it.color = c;
  it.anchor = a;
  it.bold = bold;
  it.vertical = vertical;
  items.push_back(std::move(it));
}

void Drawing::place(const Drawing& other, double dx, double dy) {
  for (DrawItem it : other.items) {
    for (auto& p : it.points) {
      p[0] += dx;
      p[1] += dy;
    }
    items.push_back(std::move(it));
  }
}

double textWidth(const std::string& text, double size) {
  const double scale = size / kHersheyCap;
  int base = 0;
  return cv::getTextSize(text, kFont, scale, thick(scale * 1.4), &base).width;
}

Image rasterize(const Drawing& d, const Image& base) {
  if (d.width <= 0 || d.height <= 0) throw std::invalid_argument("rasterize: empty drawing");
  cv::Mat img;
  if (!base.empty()) {
    if (base.width != d.width || base.height != d.height)
      throw std::invalid_argument("rasterize: base image " + std::to_string(base.width) + "x" +
                                  std::to_string(base.height) + ", drawing " +
                                  std::to_string(d.width) + "x" + std::to_string(d.height));
    cv::Mat rgba(base.height, base.width, CV_8UC4, const_cast<std::uint8_t*>(base.rgba.data()));
    cv::cvtColor(rgba, img, cv::COLOR_RGBA2BGR);
  } else {
    img =
        cv::Mat(d.height, d.width, CV_8UC3, bgr(d.fill_background ? d.background : colors::kWhite));
  }
  for (const auto& it : d.items) {
    switch (it.kind) {
      case DrawItem::Kind::kPolyline: {
        if (it.points.size() == 1) {
          cv::circle(img, pt(it.points[0]), thick(it.width / 2), bgr(it.color), cv::FILLED,
                     cv::LINE_AA);
          break;
        }
        if (it.dashed) {
          dashedSegments(img, it.points, it.color, thick(it.width));
          break;
        }
        std::vector<cv::Point> p;
        for (const auto& q : it.points) p.push_back(pt(q));
        cv::polylines(img, p, false, bgr(it.color), thick(it.width), cv::LINE_AA);
        if (it.round_caps && it.width >= 3)
          for (const auto& q : {p.front(), p.back()})
            cv::circle(img, q, thick(it.width / 2), bgr(it.color), cv::FILLED, cv::LINE_AA);
        break;
      }
      case DrawItem::Kind::kPolygon: {
        std::vector<cv::Point> p;
        for (const auto& q : it.points) p.push_back(pt(q));
        if (p.size() >= 3)
          cv::fillPoly(img, std::vector<std::vector<cv::Point>>{p}, bgr(it.color), cv::LINE_AA);
        break;
      }
      case DrawItem::Kind::kRect:
        cv::rectangle(img, pt(it.points[0]), pt(it.points[1]), bgr(it.color),
                      it.filled ? cv::FILLED : thick(it.width));
        break;
      case DrawItem::Kind::kCircle:
        cv::circle(img, pt(it.points[0]), std::max(1, static_cast<int>(std::lround(it.width))),
                   bgr(it.color), it.filled ? cv::FILLED : 1, cv::LINE_AA);
        break;
      case DrawItem::Kind::kText:
        drawText(img, it);
        break;
    }
  }
  Image out;
  out.width = img.cols;
  out.height = img.rows;
  cv::Mat rgba;
  cv::cvtColor(img, rgba, cv::COLOR_BGR2RGBA);
  out.rgba.assign(rgba.data, rgba.data + rgba.total() * 4);
  return out;
}

std::string toSvg(const Drawing& d) {
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" +
       std::to_string(d.width) + "\" height=\"" + std::to_string(d.height) + "\" viewBox=\"0 0 " +
       std::to_string(d.width) + " " + std::to_string(d.height) + "\">\n";
  if (d.fill_background)
    s += "<rect x=\"0\" y=\"0\" width=\"" + std::to_string(d.width) + "\" height=\"" +
         std::to_string(d.height) + "\" fill=\"" + hex(d.background) + "\"/>\n";
  s += "<g font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  for (const auto& it : d.items) {
    switch (it.kind) {
      case DrawItem::Kind::kPolyline:
        if (it.points.size() == 1) {
          s += "<circle cx=\"" + num(it.points[0][0]) + "\" cy=\"" + num(it.points[0][1]) +
               "\" r=\"" + num(it.width / 2) + "\" fill=\"" + hex(it.color) + "\"/>\n";
          break;
        }
        s += "<polyline points=\"" + pointsAttr(it.points) + "\" fill=\"none\" stroke=\"" +
             hex(it.color) + "\" stroke-width=\"" + num(it.width) + "\" stroke-linejoin=\"round\"" +
             (it.round_caps ? " stroke-linecap=\"round\"" : "") +
             (it.dashed ? " stroke-dasharray=\"10 6\"" : "") + "/>\n";
        break;
      case DrawItem::Kind::kPolygon:
        s += "<polygon points=\"" + pointsAttr(it.points) + "\" fill=\"" + hex(it.color) + "\"/>\n";
        break;
      case DrawItem::Kind::kRect: {
        const double x0 = std::min(it.points[0][0], it.points[1][0]),
                     y0 = std::min(it.points[0][1], it.points[1][1]);
        const double w = std::abs(it.points[1][0] - it.points[0][0]),
                     h = std::abs(it.points[1][1] - it.points[0][1]);
        s += "<rect x=\"" + num(x0) + "\" y=\"" + num(y0) + "\" width=\"" + num(w) +
             "\" height=\"" + num(h) + "\" " +
             (it.filled ? "fill=\"" + hex(it.color) + "\""
                        : "fill=\"none\" stroke=\"" + hex(it.color) + "\" stroke-width=\"" +
                              num(it.width) + "\"") +
             "/>\n";
        break;
      }
      case DrawItem::Kind::kCircle:
        s += "<circle cx=\"" + num(it.points[0][0]) + "\" cy=\"" + num(it.points[0][1]) +
             "\" r=\"" + num(it.width) + "\" " +
             (it.filled ? "fill=\"" + hex(it.color) + "\""
                        : "fill=\"none\" stroke=\"" + hex(it.color) + "\"") +
             "/>\n";
        break;
      case DrawItem::Kind::kText: {
        const char* anchor = it.anchor == Anchor::kMiddle ? "middle"
                             : it.anchor == Anchor::kEnd  ? "end"
                                                         : "start";
        s += "<text x=\"" + num(it.points[0][0]) + "\" y=\"" + num(it.points[0][1]) +
             "\" font-size=\"" + num(it.size / kCapPerEm) + "\" fill=\"" + hex(it.color) +
             "\" text-anchor=\"" + anchor + "\"" + (it.bold ? " font-weight=\"bold\"" : "") +
             (it.vertical ? " transform=\"rotate(-90 " + num(it.points[0][0]) + " " +
                                num(it.points[0][1]) + ")\""
                          : "") +
             ">" + escape(it.text) + "</text>\n";
        break;
      }
    }
  }
  s += "</g>\n</svg>\n";
  return s;
}

Drawing stackDrawings(const std::vector<Drawing>& parts) {
  Drawing out;
  if (parts.empty()) return out;
  out.background = parts.front().background;
  for (const auto& p : parts) out.width = std::max(out.width, p.width);
  double y = 0;
  for (const auto& p : parts) {
    out.place(p, 0, y);
    y += p.height;
  }
  out.height = static_cast<int>(y);
  return out;
}

Drawing besideDrawings(const Drawing& left, const Drawing& right) {
  Drawing out;
  out.background = left.background;
  out.width = left.width + right.width;
  out.height = std::max(left.height, right.height);
  out.place(left, 0, 0);
  out.place(right, left.width, 0);
  return out;
}

Drawing legendPanel(const std::vector<LegendEntry>& entries, int height, Rgb foreground,
                    Rgb background, const std::string& title) {
  constexpr double kRow = 18, kText = 10, kSwatch = 24, kGap = 6, kPad = 10;
  Drawing d;
  d.background = background;
  d.height = std::max(height, 40);
  const double top = kPad + (title.empty() ? 0 : kRow + 4);
  const int rows = std::max(1, static_cast<int>((d.height - top - kPad) / kRow));
  double x = kPad;
  if (!title.empty())
    d.text({kPad, kPad + kText}, title, kText + 1, foreground, Anchor::kStart, true);
  for (std::size_t c0 = 0; c0 < entries.size(); c0 += static_cast<std::size_t>(rows)) {
    const std::size_t c1 = std::min(entries.size(), c0 + static_cast<std::size_t>(rows));
    double colWidth = 0;
    for (std::size_t i = c0; i < c1; ++i) {
      const auto& e = entries[i];
      const double y = top + kRow * static_cast<double>(i - c0) + kRow / 2;
      if (e.dashed) {
        d.line({x, y}, {x + 9, y}, e.color, 3);
        d.line({x + 15, y}, {x + kSwatch, y}, e.color, 3);
      } else {
        d.line({x, y}, {x + kSwatch, y}, e.color, 3);
      }
      d.text({x + kSwatch + kGap, y + kText / 2}, e.label, kText, foreground);
      colWidth = std::max(colWidth, kSwatch + kGap + textWidth(e.label, kText));
    }
    x += colWidth + 2 * kPad;
  }
  if (!title.empty())
    x = std::max(x, kPad * 2 + 1.1 * textWidth(title, kText + 1));  // 1.1: drawn bold
  d.width = static_cast<int>(std::ceil(x));
  return d;
}

}  // namespace dqm::render
