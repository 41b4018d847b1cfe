// The VTK peer of bench_table1: the same volume (native scalar type when the file's rescale
// is the identity, else physical floats), transfer function (the window/level and points of
// ours mapped to vtkColorTransferFunction / vtkPiecewiseFunction at physical values, scalar
// opacity unit distance 1 mm, since our opacities are per 1 mm slab), sample distance, image
// size and camera (eye, focal point, view up, vertical view angle, near/far) as
// bench/table1_scenes.h defines them, rendered by
//   vtkGPUVolumeRayCastMapper: plain, one clip plane (the half-space of our
//     ray.analytic.half-space-cut row), a binary mask (the concave object as a probe mask:
//     our ray.voxel-binary.concave-probe row), shaded (Blinn-Phong, headlight);
//   vtkFixedPointVolumeRayCastMapper: plain, clip plane, shaded (AutoAdjustSampleDistances
//     off, image sample distance 1).
// Frame time: median of --frames Render() + glFinish (WaitForCompletion) after one warm-up.
// Prints TSV (dataset, row, our row, size, ms) on stdout. Needs an X display (xvfb-run).
//
//   xvfb-run -s '-screen 0 2100x2100x24' build/bench/vtk_peer/incise_vtk_peer
//       [--data engine,bonsai,ct] [--sizes 512,1024] [--frames 5] [--data-root DIR] [--save DIR]
#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPNGWriter.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_common.h"
#include "bench/table1_scenes.h"
#include "io/load.h"

namespace incise::bench {
namespace {

// Our grid as a vtkImageData on world axes: axes whose direction is -e flipped in memory
// (VTK 9.1's volume mappers take an axis-aligned image). Other orientations are refused.
struct Flip {
  glm::ivec3 sign{1};
  glm::dvec3 origin{0.0};
};
Flip axisFlip(const Grid& g, const std::string& file) {
  Flip f;
  for (int a = 0; a < 3; ++a) {
    const glm::dvec3 col = g.direction[a];
    if (std::abs(std::abs(col[a]) - 1.0) > 1e-6)
      throw std::invalid_argument(file + ": direction: the VTK peer takes axis-aligned grids only");
    f.sign[a] = col[a] > 0 ? 1 : -1;
  }
  for (int a = 0; a < 3; ++a) f.origin[a] = f.sign[a] > 0 ? g.origin[a] : g.origin[a] - g.spacing[a] * (g.dims[a] - 1);
  return f;
}

template <typename T>
void fillFlipped(vtkImageData* img, const Grid& g, const Flip& f, int vtkType, const std::vector<T>& src) {
  img->AllocateScalars(vtkType, 1);
  T* dst = static_cast<T*>(img->GetScalarPointer());
  const glm::ivec3 d = g.dims;
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) {
        const int si = f.sign.x > 0 ? i : d.x - 1 - i, sj = f.sign.y > 0 ? j : d.y - 1 - j,
                  sk = f.sign.z > 0 ? k : d.z - 1 - k;
        dst[(size_t(k) * d.y + j) * d.x + i] = src[g.linearIndex(si, sj, sk)];
      }
}

vtkSmartPointer<vtkImageData> makeImage(const Grid& g, const Flip& f) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(g.dims.x, g.dims.y, g.dims.z);
  img->SetSpacing(g.spacing.x, g.spacing.y, g.spacing.z);
  img->SetOrigin(f.origin.x, f.origin.y, f.origin.z);
  return img;
}

vtkSmartPointer<vtkImageData> volumeImage(const Dataset& d) {
  LoadOptions opt;
  opt.progress = false;
  const Volume v = loadVolume(d.path, opt);
  const Grid& g = d.data.grid;
  const Flip f = axisFlip(g, d.path);
  auto img = makeImage(g, f);
  const bool identity = v.rescaleSlope() == 1.0 && v.rescaleIntercept() == 0.0;
  if (identity && std::holds_alternative<std::vector<uint8_t>>(v.voxels()))
    fillFlipped(img, g, f, VTK_UNSIGNED_CHAR, std::get<std::vector<uint8_t>>(v.voxels()));
  else if (identity && std::holds_alternative<std::vector<int16_t>>(v.voxels()))
    fillFlipped(img, g, f, VTK_SHORT, std::get<std::vector<int16_t>>(v.voxels()));
  else
    fillFlipped(img, g, f, VTK_FLOAT, d.data.values);
  return img;
}

// The concave object of the table as a probe mask (255 inside): the segment's labels, or
// the torus of sceneFor evaluated at the voxel centres.
vtkSmartPointer<vtkImageData> maskImage(const Dataset& d, const Scene& s) {
  const Grid& g = d.data.grid;
  const Flip f = axisFlip(g, d.path);
  std::vector<uint8_t> m(g.voxelCount(), 0);
  const ClipObject& o = s.clip.objects.at(0);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const size_t li = g.linearIndex(i, j, k);
        bool in = false;
        if (o.shape)
          in = o.shape->inside(g.toWorld(glm::dvec3(i, j, k)));
        else
          for (int l : o.labels) in = in || d.data.labels->labels[li] == l;
        m[li] = in ? 255 : 0;
      }
  auto img = makeImage(g, f);
  fillFlipped(img, g, f, VTK_UNSIGNED_CHAR, m);
  return img;
}

void applyTransferFunction(const TransferFunction& tf, vtkVolumeProperty* p) {
  vtkNew<vtkColorTransferFunction> colour;
  vtkNew<vtkPiecewiseFunction> opacity;
  const double lo = tf.level - 0.5 * tf.window;
  for (const TfPoint& pt : tf.points) {
    const double v = lo + pt.u * tf.window;
    colour->AddRGBPoint(v, pt.colour.r, pt.colour.g, pt.colour.b);
    opacity->AddPoint(v, pt.opacity);
  }
  colour->ClampingOn();
  opacity->ClampingOn();
  p->SetColor(colour);
  p->SetScalarOpacity(opacity);
  p->SetScalarOpacityUnitDistance(1.0);
  p->SetInterpolationTypeToLinear();
}

void applyCamera(const Camera& c, vtkRenderer* r) {
  const Camera::Frame f = c.frame();
  vtkCamera* vc = r->GetActiveCamera();
  vc->SetPosition(f.eye.x, f.eye.y, f.eye.z);
  const glm::dvec3 focal = f.eye + c.distance * f.forward;
  vc->SetFocalPoint(focal.x, focal.y, focal.z);
  vc->SetViewUp(f.up.x, f.up.y, f.up.z);
  vc->SetViewAngle(c.fovYDeg);
  vc->SetClippingRange(c.nearMm, c.farMm);
}

struct PeerRow {
  std::string id, ours;
  bool gpu;
  bool plane, mask, shaded;
};

double renderMs(vtkRenderWindow* win, int frames) {
  auto* gl = vtkOpenGLRenderWindow::SafeDownCast(win);
  win->Render();  // warm-up: uploads, shader builds
  if (gl) gl->WaitForCompletion();
  std::vector<double> ms;
  for (int i = 0; i < frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    win->Render();
    if (gl) gl->WaitForCompletion();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return median(ms);
}

int run(int argc, char** argv) {
  std::vector<std::string> data = datasetNames();
  std::vector<int> sizes = {512, 1024};
  int frames = 5;
  std::string root = INCISE_SHARED_DATA;
  std::string save;  // folder for a PNG of each row's last frame
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(a + ": expected a value");
    const std::string v = argv[++i];
    if (a == "--data") {
      data = split(v);
    } else if (a == "--sizes") {
      sizes.clear();
      for (const auto& s : split(v)) sizes.push_back(std::stoi(s));
    } else if (a == "--frames") {
      frames = std::stoi(v);
    } else if (a == "--data-root") {
      root = v;
    } else if (a == "--save") {
      save = v;
    } else {
      throw std::invalid_argument("unknown option '" + a + "'");
    }
  }
  const std::vector<PeerRow> rows = {
      {"vtk-gpu.plain", "ray.none.off", true, false, false, false},
      {"vtk-gpu.clip-plane", "ray.analytic.half-space-cut.off", true, true, false, false},
      {"vtk-gpu.binary-mask", "ray.voxel-binary.concave-probe.off", true, false, true, false},
      {"vtk-gpu.shaded", "ray.none.volume", true, false, false, true},
      {"vtk-fixed.plain", "ray.none.off", false, false, false, false},
      {"vtk-fixed.clip-plane", "ray.analytic.half-space-cut.off", false, true, false, false},
      {"vtk-fixed.shaded", "ray.none.volume", false, false, false, true},
  };
  std::cout << "dataset\trow\tours\tsize\tms\n";
  bool printedDevice = false;
  for (const auto& name : data) {
    const Dataset d = loadDataset(name, root);
    auto image = volumeImage(d);
    for (const PeerRow& pr : rows) {
      for (int size : sizes) {
        const Row* row = nullptr;
        const auto all = table1Rows();
        for (const auto& r : all)
          if (r.id == pr.ours) row = &r;
        const Scene s = sceneFor(d, *row, size);
        vtkNew<vtkRenderWindow> win;
        win->SetSize(size, size);
        win->SetMultiSamples(0);
        win->SetOffScreenRendering(1);
        vtkNew<vtkRenderer> ren;
        ren->SetBackground(0, 0, 0);
        win->AddRenderer(ren);
        vtkNew<vtkVolumeProperty> prop;
        applyTransferFunction(d.tf, prop);
        if (pr.shaded) {
          prop->ShadeOn();
          prop->SetAmbient(s.shading.ambient);
          prop->SetDiffuse(s.shading.diffuse);
          prop->SetSpecular(s.shading.specular);
          prop->SetSpecularPower(s.shading.shininess);
        }
        vtkSmartPointer<vtkVolumeMapper> mapper;
        if (pr.gpu) {
          auto m = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
          m->SetAutoAdjustSampleDistances(0);
          m->SetSampleDistance(float(s.render.stepMm));
          m->SetInputData(image);
          if (pr.mask) {
            m->SetMaskInput(maskImage(d, s));
            m->SetMaskTypeToBinary();
          }
          mapper = m;
        } else {
          auto m = vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New();
          m->SetAutoAdjustSampleDistances(0);
          m->SetSampleDistance(float(s.render.stepMm));
          m->SetImageSampleDistance(1.0);
          m->SetInputData(image);
          mapper = m;
        }
        if (pr.plane) {
          const ClipShape& hs = *s.clip.objects.at(0).shape;
          const glm::dvec3 n = hs.rotation[2];  // outward normal; the cut keeps this side
          vtkNew<vtkPlane> plane;
          plane->SetOrigin(hs.centre.x, hs.centre.y, hs.centre.z);
          plane->SetNormal(n.x, n.y, n.z);
          mapper->AddClippingPlane(plane);
        }
        vtkNew<vtkVolume> vol;
        vol->SetMapper(mapper);
        vol->SetProperty(prop);
        ren->AddVolume(vol);
        applyCamera(s.camera, ren);
        const double ms = renderMs(win, frames);
        if (!save.empty()) {
          vtkNew<vtkWindowToImageFilter> grab;
          grab->SetInput(win);
          grab->ReadFrontBufferOff();
          vtkNew<vtkPNGWriter> png;
          png->SetFileName((save + "/" + d.name + "." + pr.id + "." + std::to_string(size) + ".png").c_str());
          png->SetInputConnection(grab->GetOutputPort());
          png->Write();
        }
        if (!printedDevice) {
          if (auto* gl = vtkOpenGLRenderWindow::SafeDownCast(win.GetPointer())) {
            const std::string caps = gl->ReportCapabilities();
            const size_t at = caps.find("OpenGL renderer string:");
            std::cerr << "VTK device: "
                      << (at == std::string::npos ? caps.substr(0, 200) : caps.substr(at, caps.find('\n', at) - at))
                      << "\n";
          }
          printedDevice = true;
        }
        std::cout << d.name << "\t" << pr.id << "\t" << pr.ours << "\t" << size << "\t" << ms << std::endl;
      }
    }
  }
  return 0;
}

}  // namespace
}  // namespace incise::bench

int main(int argc, char** argv) {
  try {
    return incise::bench::run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "incise_vtk_peer: " << e.what() << "\n";
    return 1;
  }
}
