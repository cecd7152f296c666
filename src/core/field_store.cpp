#include "ehm/core/field_store.hpp"

#include "ehm/core/error.hpp"

#include <algorithm>

namespace ehm {

void FieldStore::keep_text(const std::string &name, std::function<std::string()> get,
                           std::function<void(std::string)> set) {
    kept_.push_back(
        {name, [get = std::move(get), name](io::CheckpointWriter &w) { w.add_text(name, get()); },
         [set = std::move(set), name](const io::CheckpointReader &r) { set(r.text(name)); }});
}

void FieldStore::save(io::CheckpointWriter &w) const {
    for (const auto &k : kept_)
        k.save(w);
}

void FieldStore::restore(const io::CheckpointReader &r) const {
    for (const auto &k : kept_)
        k.restore(r);
}

std::vector<std::string> FieldStore::kept_names() const {
    std::vector<std::string> names;
    for (const auto &k : kept_)
        names.push_back(k.name);
    return names;
}

void FieldStore::add_frame_field(std::string key, std::string name, int components,
                                 std::function<void(std::vector<double> &)> compute) {
    if (has_field(name))
        throw RunError("field store: the frame field '" + name + "' is registered twice");
    FrameField f;
    f.key = std::move(key);
    f.name = std::move(name);
    f.components = components;
    f.compute = std::move(compute);
    fields_.push_back(std::move(f));
}

const FrameField &FieldStore::field(std::string_view name) {
    const auto it = std::find_if(fields_.begin(), fields_.end(),
                                 [&](const FrameField &f) { return f.name == name; });
    if (it == fields_.end())
        throw RunError("field store: no frame field '" + std::string(name) + "'");
    if (it->stamp != frame_) {
        it->compute(it->values);
        it->stamp = frame_;
    }
    return *it;
}

bool FieldStore::has_field(std::string_view name) const {
    return std::any_of(fields_.begin(), fields_.end(),
                       [&](const FrameField &f) { return f.name == name; });
}

std::vector<std::string> FieldStore::fields_of(std::string_view key) const {
    std::vector<std::string> names;
    for (const auto &f : fields_)
        if (f.key == key)
            names.push_back(f.name);
    return names;
}

std::vector<std::string> FieldStore::field_names() const {
    std::vector<std::string> names;
    for (const auto &f : fields_)
        names.push_back(f.name);
    return names;
}

} // namespace ehm
