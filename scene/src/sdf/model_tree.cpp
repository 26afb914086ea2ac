// ModelLibrary: models, their nested models and includes, and the model files includes name.

#include <fmt/format.h>

#include <cstring>

#include "model_library.hpp"

namespace faultnav::sdf_detail {
namespace fs = std::filesystem;
namespace {

struct PendingCollision {
  RawPose pose;
  CollisionSpec spec;
};

struct PendingLink {
  std::string name;
  std::vector<PendingCollision> collisions;
};

void warn_ignored_frame(Diagnostics& d, const XmlSource& source, const tinyxml2::XMLElement& owner,
                        const RawPose& pose) {
  if (pose.ignored_frame.empty()) return;
  d.warn("pose_frame_ignored",
         fmt::format("{}: <pose frame='{}'> is ignored in SDFormat {}.{}, as Gazebo Classic ignores it",
                     source.where(owner), pose.ignored_frame, source.version().major, source.version().minor));
}

// Joints are frames too (at their child link by default); only those whose child is a link here.
void add_joint_frames(const XmlSource& source, const tinyxml2::XMLElement& model,
                      const std::vector<PendingLink>& links, std::vector<FrameEntry>& entries) {
  for_each_child(model, "joint", [&](const tinyxml2::XMLElement& j) {
    const char* name = j.Attribute("name");
    const auto* child = j.FirstChildElement("child");
    if (name == nullptr || child == nullptr) return;
    const std::string child_link = XmlSource::text(*child);
    if (std::none_of(links.begin(), links.end(), [&](const PendingLink& l) { return l.name == child_link; })) return;
    entries.push_back({name, source.pose_of(j), child_link, nullptr, "", &j});
  });
}

}  // namespace

std::vector<ScopeMember> ModelLibrary::members_of(const XmlSource& source, const tinyxml2::XMLElement& model) {
  std::vector<ScopeMember> out;
  for (const auto* c = model.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    if (std::strcmp(c->Name(), "model") == 0) {
      out.push_back(read_model(source, *c));
    } else if (std::strcmp(c->Name(), "include") == 0) {
      if (auto member = read_include(source, *c)) out.push_back(std::move(*member));
    }
  }
  return out;
}

ScopeMember ModelLibrary::read_model(const XmlSource& source, const tinyxml2::XMLElement& model) {
  auto spec = std::make_shared<ModelSpec>();
  spec->name = source.name_of(model);
  check_name(source, model, spec->name);
  spec->own_pose = source.pose_of(model);
  warn_ignored_frame(diagnostics_, source, model, spec->own_pose);
  std::vector<FrameEntry> entries;
  std::vector<PendingLink> links;
  for_each_child(model, "link", [&](const tinyxml2::XMLElement& l) {
    PendingLink link{source.name_of(l), {}};
    check_link(source, l, link.name);
    const RawPose pose = source.pose_of(l);
    warn_ignored_frame(diagnostics_, source, l, pose);
    entries.push_back({link.name, pose, "", nullptr, "", &l});
    for_each_child(l, "collision", [&](const tinyxml2::XMLElement& c) {
      const RawPose collision_pose = source.pose_of(c);
      warn_ignored_frame(diagnostics_, source, c, collision_pose);
      if (auto spec_c = read_collision(source, c, spec->name + "::" + link.name)) {
        link.collisions.push_back({collision_pose, std::move(*spec_c)});
      }
    });
    links.push_back(std::move(link));
  });
  if (source.version().has_frame_semantics()) {
    for_each_child(model, "frame", [&](const tinyxml2::XMLElement& f) {
      const std::string name = source.name_of(f);
      check_name(source, f, name);
      const char* attached = f.Attribute("attached_to");
      entries.push_back({name, source.pose_of(f), attached != nullptr ? attached : "", nullptr, "", &f});
    });
    add_joint_frames(source, model, links, entries);
  }
  std::vector<ScopeMember> members = members_of(source, model);
  for (const auto& m : members) entries.push_back(m.entry);
  FrameScope scope(source, "__model__", std::move(entries));
  for (PendingLink& pending : links) {
    LinkSpec link{pending.name, scope.pose_of(pending.name), {}};
    for (PendingCollision& c : pending.collisions) {
      c.spec.pose_in_link = c.pose.relative_to.empty()
                                ? c.pose.transform
                                : link.pose_in_model.inverse() * scope.frame(c.pose.relative_to, model) * c.pose.transform;
      link.collisions.push_back(std::move(c.spec));
    }
    spec->links.push_back(std::move(link));
  }
  for (const auto& m : members) spec->nested.push_back({m.entry.name, scope.pose_of(m.entry.name), m.model});
  for (const auto& e : scope.entries()) spec->frames.emplace(e.name, scope.pose_of(e.name));
  if (spec->links.empty() && spec->nested.empty()) {
    diagnostics_.warn("model_without_link",
                      fmt::format("{}: model '{}' has no link (it has no collision geometry)", source.where(model),
                                  spec->name));
  }
  const char* placement = model.Attribute("placement_frame");
  ScopeMember out{{spec->name, spec->own_pose, "", spec.get(), placement != nullptr ? placement : "", &model}, spec};
  return out;
}

// Gazebo's light-only and ground-only models, known without a model path.
std::optional<ScopeMember> ModelLibrary::builtin(const std::string& uri, const tinyxml2::XMLElement& include) const {
  std::shared_ptr<ModelSpec> spec;
  if (uri == "model://sun") {
    spec = std::make_shared<ModelSpec>();
    spec->name = "sun";
  } else if (uri == "model://ground_plane") {
    spec = ground_plane_model_spec();
  } else {
    return std::nullopt;
  }
  return ScopeMember{{spec->name, {}, "", spec.get(), "", &include}, spec};
}

std::optional<ScopeMember> ModelLibrary::read_include(const XmlSource& source, const tinyxml2::XMLElement& include) {
  const auto* uri_element = include.FirstChildElement("uri");
  if (uri_element == nullptr) source.fail(include, "has no <uri>");
  const std::string uri = XmlSource::text(*uri_element);
  const Lookup found = is_remote_uri(uri) ? Lookup{} : find_model_file(uri, source.path(), paths_);
  if (!found.found) {
    if (auto b = builtin(uri, include)) {
      if (include.FirstChildElement("pose") != nullptr) b->entry.pose = source.pose_of(include);
      if (const auto* name = include.FirstChildElement("name")) b->entry.name = XmlSource::text(*name);
      return b;
    }
    const std::string miss =
        is_remote_uri(uri) ? fmt::format("'{}' cannot be fetched offline", uri) : found.describe_miss(uri);
    if (!options_.skip_missing_models) source.fail(*uri_element, fmt::format("model {}", miss));
    diagnostics_.warn("missing_include", fmt::format("{}: include skipped: model {}", source.where(*uri_element), miss));
    diagnostics_.skipped(uri);
    return std::nullopt;
  }
  auto spec = model_file(*found.found, source, include);
  FrameEntry entry{spec->name, RawPose{spec->own_pose.transform, "", ""}, "", spec.get(), "", &include};
  if (const auto* name = include.FirstChildElement("name")) entry.name = XmlSource::text(*name);
  if (include.FirstChildElement("pose") != nullptr) {
    entry.pose = source.pose_of(include);
    warn_ignored_frame(diagnostics_, source, include, entry.pose);
  }
  if (const auto* placement = include.FirstChildElement("placement_frame")) {
    entry.placement_frame = XmlSource::text(*placement);
  }
  return ScopeMember{entry, spec};
}

std::shared_ptr<const ModelSpec> ModelLibrary::model_file(const fs::path& file, const XmlSource& source,
                                                          const tinyxml2::XMLElement& asking) {
  std::error_code ec;
  const fs::path key = fs::weakly_canonical(file, ec);
  if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
  if (std::find(reading_.begin(), reading_.end(), key) != reading_.end()) {
    source.fail(asking, fmt::format("'{}' includes itself", file.string()));
  }
  if (file.extension() == ".urdf") {
    source.fail(asking, fmt::format("'{}' is URDF: convert it to SDF first (gz sdf -p)", file.string()));
  }
  reading_.push_back(key);
  const XmlSource model_source(file);
  const auto& root = model_source.sdf_root();
  std::shared_ptr<const ModelSpec> spec;
  if (const auto* model = root.FirstChildElement("model")) {
    spec = read_model(model_source, *model).model;
  } else if (root.FirstChildElement("world") != nullptr) {
    source.fail(asking, fmt::format("'{}' is a world, not a model", file.string()));
  } else {  // a light or an actor: nothing that collides
    auto empty = std::make_shared<ModelSpec>();
    const auto* first = root.FirstChildElement();
    empty->name = first != nullptr && first->Attribute("name") != nullptr ? first->Attribute("name")
                                                                            : file.parent_path().filename().string();
    spec = empty;
  }
  reading_.pop_back();
  cache_.emplace(key, spec);
  return spec;
}

}  // namespace faultnav::sdf_detail
