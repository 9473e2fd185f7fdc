// Reading and writing STEP assemblies through OpenCASCADE's XCAF document model.
#include "constraint/step/step_assembly.h"

#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <utility>

#include <Eigen/Dense>
#include <IFSelect_ReturnStatus.hxx>
#include <Message.hxx>
#include <Message_Gravity.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_StepModelType.hxx>
#include <Standard_Failure.hxx>
#include <TCollection_AsciiString.hxx>
#include <TCollection_ExtendedString.hxx>
#include <TDF_Label.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDF_Tool.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_ColorType.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_Location.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include "occt_convert.h"

namespace constraint::step {

using internal::RigidInverse;
using internal::ToMatrix;
using internal::ToTrsf;

/// The OCAF document of a StepAssembly and, per tree node, the label it came from.
class StepDocument {
 public:
  Handle(TDocStd_Document) doc;
  std::vector<TDF_Label> labels;    ///< Per node: the component label (root: the root label).
  std::vector<bool> is_component;   ///< Per node.
  /// Per node: a component whose parent definition occurs once in the expanded tree, so
  /// changing its location moves this occurrence only.
  std::vector<bool> movable;
  std::mutex write_mutex;
};

namespace {

// OCCT reports failures as Standard_Failure; a message for our one-line errors.
std::string FailureText(const Standard_Failure& failure) {
  const char* text = failure.GetMessageString();
  std::string type = failure.DynamicType()->Name();
  return text != nullptr && *text != '\0' ? type + ": " + text : type;
}

std::string LabelName(const TDF_Label& label) {
  Handle(TDataStd_Name) name;
  if (!label.FindAttribute(TDataStd_Name::GetID(), name)) return {};
  TCollection_AsciiString utf8(name->Get());  // UTF-8 for non-ASCII characters
  std::string s = utf8.ToCString();
  // XCAF names unnamed components after their referred label ("=>[0:1:1:2]").
  if (s.rfind("=>", 0) == 0) return {};
  return s;
}

std::string Entry(const TDF_Label& label) {
  TCollection_AsciiString entry;
  TDF_Tool::Entry(label, entry);
  return entry.ToCString();
}

std::optional<Rgb> LabelColor(const Handle(XCAFDoc_ColorTool)& colors, const TDF_Label& label,
                              bool sub_shapes = false) {
  Quantity_Color color;
  for (XCAFDoc_ColorType type : {XCAFDoc_ColorSurf, XCAFDoc_ColorGen, XCAFDoc_ColorCurv}) {
    if (colors->GetColor(label, type, color)) {
      Rgb rgb;
      color.Values(rgb[0], rgb[1], rgb[2], Quantity_TOC_sRGB);
      return rgb;
    }
  }
  if (sub_shapes) {  // a part coloured solid by solid (as the STEP reader often stores it)
    TDF_LabelSequence subs;
    XCAFDoc_ShapeTool::GetSubShapes(label, subs);
    for (int i = 1; i <= subs.Length(); ++i) {
      if (auto rgb = LabelColor(colors, subs.Value(i))) return rgb;
    }
  }
  return std::nullopt;
}

bool HasFaces(const TopoDS_Shape& shape) {
  return !shape.IsNull() && TopExp_Explorer(shape, TopAbs_FACE).More();
}

// The names XCAF gives unnamed shapes.
bool IsShapeTypeName(const std::string& name) {
  for (const char* type : {"COMPOUND", "COMPSOLID", "SOLID", "SHELL", "FACE", "WIRE", "EDGE", "VERTEX"}) {
    if (name == type) return true;
  }
  return false;
}

// OpenCASCADE's translators report progress and errors on the default messenger
// (std::cout). The library prints nothing: while a file is read or written the
// messenger's printers are set aside and its failures collected for our message.
class CollectingPrinter : public Message_Printer {
 public:
  CollectingPrinter() { SetTraceLevel(Message_Fail); }
  const std::string& first_failure() const { return first_; }

 protected:
  void send(const TCollection_AsciiString& text, const Message_Gravity gravity) const override {
    if (gravity >= Message_Fail && first_.empty()) first_ = text.ToCString();
  }

 private:
  mutable std::string first_;
};

class QuietMessenger {
 public:
  QuietMessenger() : collector_(new CollectingPrinter) {
    Message_SequenceOfPrinters& printers = Message::DefaultMessenger()->ChangePrinters();
    saved_ = printers;
    printers.Clear();
    printers.Append(collector_);
  }
  ~QuietMessenger() { Message::DefaultMessenger()->ChangePrinters() = saved_; }
  QuietMessenger(const QuietMessenger&) = delete;
  QuietMessenger& operator=(const QuietMessenger&) = delete;

  /// ": <first failure>" with OpenCASCADE's decorations trimmed, or "".
  std::string Detail() const {
    std::string text = collector_->first_failure();
    const size_t colon = text.find(": ");  // "**** ERR StepFile : Undefined Parsing: Line 5: …"
    if (text.rfind("****", 0) == 0 && colon != std::string::npos) text = text.substr(colon + 2);
    while (!text.empty() && (text.back() == '*' || text.back() == ' ' || text.back() == '\n')) text.pop_back();
    for (char& c : text) c = c == '\n' ? ' ' : c;
    return text.empty() ? std::string() : ": " + text;
  }

 private:
  Handle(CollectingPrinter) collector_;
  Message_SequenceOfPrinters saved_;
};

// Walks the XCAF tree depth first, expanding shared sub-assemblies.
class TreeReader {
 public:
  TreeReader(Handle(XCAFDoc_ColorTool) colors, StepAssembly* out, StepDocument* doc)
      : colors_(std::move(colors)), out_(out), doc_(doc) {}

  void Visit(const TDF_Label& label, bool component, int parent) {
    TDF_Label definition = label;
    if (component) XCAFDoc_ShapeTool::GetReferredShape(label, definition);
    const int index = static_cast<int>(out_->tree.size());
    StepNode node;
    node.product = LabelName(definition);
    node.name = component ? LabelName(label) : std::string();
    if (node.name.empty()) node.name = node.product;
    if (node.name.empty()) node.name = "unnamed";
    node.parent = parent;
    if (component) node.location = ToMatrix(XCAFDoc_ShapeTool::GetLocation(label).Transformation());
    node.color = component ? LabelColor(colors_, label) : std::nullopt;
    if (!node.color) node.color = LabelColor(colors_, definition, /*sub_shapes=*/true);
    node.is_assembly = XCAFDoc_ShapeTool::IsAssembly(definition);

    const Eigen::Matrix4d world = parent < 0 ? node.location : world_[parent] * node.location;
    std::string path = (parent < 0 ? std::string() : paths_[parent] + "/") + node.name;
    const int seen = ++path_count_[path];
    if (seen > 1) path += "#" + std::to_string(seen);

    out_->tree.push_back(node);
    world_.push_back(world);
    paths_.push_back(path);
    definitions_.push_back(Entry(definition));
    parents_definition_.push_back(parent < 0 ? std::string() : definitions_[parent]);
    doc_->labels.push_back(label);
    doc_->is_component.push_back(component);
    ++definition_uses_[definitions_.back()];
    if (parent >= 0) out_->tree[parent].children.push_back(index);

    if (out_->tree[index].is_assembly) {
      TDF_LabelSequence components;
      XCAFDoc_ShapeTool::GetComponents(definition, components, false);
      // An AP203 product often holds its solid and a faceless representation (points,
      // curves) side by side: then only the shapes with faces are parts.
      std::vector<bool> faceless(components.Length() + 1, false);
      bool any_faces = false;
      for (int c = 1; c <= components.Length(); ++c) {
        TDF_Label ref;
        if (!XCAFDoc_ShapeTool::GetReferredShape(components.Value(c), ref) ||
            XCAFDoc_ShapeTool::IsAssembly(ref)) {
          continue;
        }
        faceless[c] = !HasFaces(XCAFDoc_ShapeTool::GetShape(ref));
        any_faces = any_faces || !faceless[c];
      }
      for (int c = 1; c <= components.Length(); ++c) {
        if (!(any_faces && faceless[c])) Visit(components.Value(c), true, index);
      }
      return;
    }
    TopoDS_Shape shape = XCAFDoc_ShapeTool::GetShape(definition);
    StepPart part;
    part.name = out_->tree[index].name;
    part.product = out_->tree[index].product;
    part.path = path;
    part.node = index;
    part.placement = world;
    part.color = out_->tree[index].color;
    part.shape = std::move(shape);
    out_->tree[index].part = static_cast<int>(out_->parts.size());
    out_->parts.push_back(std::move(part));
  }

  void Finish() {
    // A product whose shape XCAF split off as an unnamed child ("PLATE" holding "SOLID"
    // beside an empty "COMPOUND") is the part: it gives the name.
    for (StepPart& part : out_->parts) {
      const int parent = out_->tree[part.node].parent;
      if (parent < 0 || !IsShapeTypeName(part.name)) continue;
      int shapes = 0;
      for (int child : out_->tree[parent].children) shapes += out_->tree[child].part >= 0;
      if (shapes != 1) continue;
      part.name = out_->tree[parent].name;
      part.product = out_->tree[parent].product;
      if (!part.color) part.color = out_->tree[parent].color;
    }
    doc_->movable.assign(out_->tree.size(), false);
    for (size_t i = 0; i < out_->tree.size(); ++i) {
      doc_->movable[i] = doc_->is_component[i] && definition_uses_[parents_definition_[i]] == 1;
    }
  }

 private:
  Handle(XCAFDoc_ColorTool) colors_;
  StepAssembly* out_;
  StepDocument* doc_;
  std::vector<Eigen::Matrix4d> world_;
  std::vector<std::string> paths_;
  std::vector<std::string> definitions_;
  std::vector<std::string> parents_definition_;
  std::map<std::string, int> path_count_;
  std::map<std::string, int> definition_uses_;
};

// Fills assembly->tree and parts from the document's free shapes.
void ReadTree(const Handle(TDocStd_Document)& doc, StepAssembly* assembly) {
  auto shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  auto colors = XCAFDoc_DocumentTool::ColorTool(doc->Main());
  TreeReader reader(colors, assembly, assembly->document.get());
  TDF_LabelSequence roots;
  shapes->GetFreeShapes(roots);
  for (int r = 1; r <= roots.Length(); ++r) reader.Visit(roots.Value(r), false, -1);
  reader.Finish();
}

Handle(TDocStd_Document) NewDocument() {
  Handle(TDocStd_Document) doc;
  XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
  return doc;
}

}  // namespace

double RigidDefect(const Eigen::Matrix4d& t) {
  const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
  double defect = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  defect = std::max(defect, std::abs(r.determinant() - 1.0));
  defect = std::max(defect, (t.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff());
  return std::isfinite(defect) ? defect : INFINITY;
}

StatusOr<int> StepAssembly::FindPart(std::string_view key) const {
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].path == key) return static_cast<int>(i);
  }
  for (auto field : {&StepPart::name, &StepPart::product}) {
    std::vector<int> found;
    for (size_t i = 0; i < parts.size(); ++i) {
      if (parts[i].*field == key) found.push_back(static_cast<int>(i));
    }
    if (found.size() == 1) return found[0];
    if (found.size() > 1) {
      std::string list;
      for (int i : found) list += (list.empty() ? "'" : ", '") + parts[i].path + "'";
      return Status::Error("'" + std::string(key) + "' names " + std::to_string(found.size()) +
                           " parts: give the path (" + list + ")");
    }
  }
  std::string list;
  for (size_t i = 0; i < parts.size() && i < 8; ++i) list += (i ? ", '" : "'") + parts[i].path + "'";
  if (parts.size() > 8) list += ", …";
  return Status::NotFound("no part named '" + std::string(key) + "' (parts: " + list + ")");
}

std::vector<Eigen::Matrix4d> StepAssembly::Placements() const {
  std::vector<Eigen::Matrix4d> placements;
  placements.reserve(parts.size());
  for (const StepPart& part : parts) placements.push_back(part.placement);
  return placements;
}

StatusOr<StepAssembly> ReadStepAssembly(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status::Error(path + ": cannot open: " +
                         (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
  }
  if (!std::ifstream(path).good()) return Status::Error(path + ": cannot open: not readable");
  try {
    QuietMessenger quiet;
    STEPCAFControl_Reader reader;
    reader.SetColorMode(true);
    reader.SetNameMode(true);
    reader.SetLayerMode(true);
    const IFSelect_ReturnStatus status = reader.ReadFile(path.c_str());
    if (status != IFSelect_RetDone) {
      return Status::Error(path + ": not a readable STEP file" +
                           (status == IFSelect_RetVoid ? " (no entities)" : " (syntax errors)") +
                           quiet.Detail());
    }
    StepAssembly assembly;
    assembly.source = path;
    assembly.document = std::make_shared<StepDocument>();
    assembly.document->doc = NewDocument();
    if (!reader.Transfer(assembly.document->doc)) {
      return Status::Error(path + ": no shape could be transferred from the STEP file");
    }
    ReadTree(assembly.document->doc, &assembly);
    if (assembly.parts.empty()) return Status::Error(path + ": the STEP file holds no part");
    return assembly;
  } catch (const Standard_Failure& failure) {
    return Status::Error(path + ": reading failed: " + FailureText(failure));
  } catch (const std::exception& e) {
    return Status::Error(path + ": reading failed: " + e.what());
  }
}

StatusOr<StepAssembly> CreateStepAssembly(const std::string& name, std::span<const NewPart> parts) {
  if (parts.empty()) return Status::Error(name + ": an assembly needs at least one part");
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string where = name + ": parts[" + std::to_string(i) + "] (" + parts[i].name + ")";
    if (parts[i].shape.IsNull()) return Status::Error(where + ": the shape is empty");
    if (RigidDefect(parts[i].placement) > 1e-9) {
      return Status::Error(where + ": the placement is not a rigid transform");
    }
  }
  try {
    StepAssembly assembly;
    assembly.source = name;
    assembly.document = std::make_shared<StepDocument>();
    Handle(TDocStd_Document) doc = NewDocument();
    assembly.document->doc = doc;
    auto shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
    auto colors = XCAFDoc_DocumentTool::ColorTool(doc->Main());
    const TDF_Label root = shapes->NewShape();
    TDataStd_Name::Set(root, TCollection_ExtendedString(name.c_str(), /*isMultiByte=*/true));
    for (const NewPart& part : parts) {
      const TDF_Label product = shapes->AddShape(part.shape, /*makeAssembly=*/false);
      TDataStd_Name::Set(product, TCollection_ExtendedString(part.name.c_str(), true));
      const TDF_Label component =
          shapes->AddComponent(root, product, TopLoc_Location(ToTrsf(part.placement)));
      TDataStd_Name::Set(component, TCollection_ExtendedString(part.name.c_str(), true));
      if (part.color) {
        const Rgb& c = *part.color;
        colors->SetColor(product, Quantity_Color(c[0], c[1], c[2], Quantity_TOC_sRGB),
                         XCAFDoc_ColorGen);
      }
    }
    shapes->UpdateAssemblies();
    ReadTree(doc, &assembly);
    return assembly;
  } catch (const Standard_Failure& failure) {
    return Status::Error(name + ": building the assembly failed: " + FailureText(failure));
  }
}

Status WriteStepAssembly(const StepAssembly& assembly, std::span<const Eigen::Matrix4d> placements,
                         const std::string& path) {
  if (!assembly.document || assembly.document->doc.IsNull()) {
    return Status::BadState(path + ": the assembly has no document (read or create it first)");
  }
  if (placements.size() != assembly.parts.size()) {
    return Status::Error(path + ": " + std::to_string(placements.size()) + " placements for " +
                         std::to_string(assembly.parts.size()) + " parts");
  }
  StepDocument& doc = *assembly.document;
  // Per movable node: its new location, and the part that asked for it.
  std::map<int, std::pair<Eigen::Matrix4d, int>> moves;
  for (size_t i = 0; i < assembly.parts.size(); ++i) {
    const StepPart& part = assembly.parts[i];
    if ((placements[i] - part.placement).cwiseAbs().maxCoeff() <= 1e-12) continue;
    const std::string where = path + ": part '" + part.path + "'";
    if (RigidDefect(placements[i]) > 1e-9) {
      return Status::Error(where + ": the placement is not a rigid transform");
    }
    std::vector<int> chain;  // root … part
    for (int n = part.node; n >= 0; n = assembly.tree[n].parent) chain.insert(chain.begin(), n);
    int k = static_cast<int>(chain.size()) - 1;
    while (k >= 0 && !doc.movable[chain[k]]) --k;
    if (k < 0) {
      return Status::Error(where + ": a bare root shape, not an assembly component: its "
                           "placement cannot be changed");
    }
    Eigen::Matrix4d prefix = Eigen::Matrix4d::Identity();
    for (int j = 0; j < k; ++j) prefix = prefix * assembly.tree[chain[j]].location;
    Eigen::Matrix4d suffix = Eigen::Matrix4d::Identity();
    for (size_t j = k + 1; j < chain.size(); ++j) suffix = suffix * assembly.tree[chain[j]].location;
    const Eigen::Matrix4d location = RigidInverse(prefix) * placements[i] * RigidInverse(suffix);
    auto [it, inserted] = moves.emplace(chain[k], std::make_pair(location, static_cast<int>(i)));
    if (!inserted && (it->second.first - location).cwiseAbs().maxCoeff() > 1e-9) {
      return Status::Error(where + " and part '" + assembly.parts[it->second.second].path +
                           "' would move relative to each other inside '" +
                           assembly.tree[chain[k]].name +
                           "', whose parts are shared with another occurrence");
    }
  }

  std::lock_guard lock(doc.write_mutex);
  auto shapes = XCAFDoc_DocumentTool::ShapeTool(doc.doc->Main());
  std::vector<std::pair<TDF_Label, TopLoc_Location>> saved;
  Status result = Status::Ok();
  try {
    QuietMessenger quiet;
    for (const auto& [node, move] : moves) {
      const TDF_Label& label = doc.labels[node];
      saved.emplace_back(label, XCAFDoc_ShapeTool::GetLocation(label));
      XCAFDoc_Location::Set(label, TopLoc_Location(ToTrsf(move.first)));
    }
    if (!moves.empty()) shapes->UpdateAssemblies();
    STEPCAFControl_Writer writer;
    writer.SetColorMode(true);
    writer.SetNameMode(true);
    writer.SetLayerMode(true);
    if (!writer.Transfer(doc.doc, STEPControl_AsIs)) {
      result = Status::Error(path + ": the assembly could not be translated to STEP");
    } else if (writer.Write(path.c_str()) != IFSelect_RetDone) {
      result = Status::Error(path + ": cannot write the file");
    }
  } catch (const Standard_Failure& failure) {
    result = Status::Error(path + ": writing failed: " + FailureText(failure));
  }
  try {
    for (const auto& [label, location] : saved) XCAFDoc_Location::Set(label, location);
    if (!saved.empty()) shapes->UpdateAssemblies();
  } catch (const Standard_Failure& failure) {
    if (result.ok()) result = Status::Error(path + ": restoring the document failed: " + FailureText(failure));
  }
  return result;
}

}  // namespace constraint::step
