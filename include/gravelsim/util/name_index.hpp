#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

namespace gravelsim {

// Maps names to small integers (element or unknown indices) for networks of
// millions of names. The names themselves stay where their owner keeps them
// (the element, the unknown's label); the index stores only the value and the
// name's hash in one flat array, probed linearly. std::unordered_map would
// hold a heap node and a second copy of every name, and its lookups and
// rehashes were about half of the elaboration time of a 10^6-element netlist.
//
// `name_of(value)` must give back the name stored under `value`.
class NameIndex {
public:
    [[nodiscard]] std::size_t size() const { return size_; }

    template <typename NameOf>
    [[nodiscard]] std::optional<std::uint32_t> find(std::string_view name, const NameOf& name_of) const {
        if (slots_.empty()) return std::nullopt;
        const Slot& slot = slots_[probe(name, hash_of(name), name_of)];
        if (!slot.occupied()) return std::nullopt;
        return slot.value;
    }

    // Stores `value` under `name` unless the name is present; returns the
    // value stored under it and whether it was inserted now.
    template <typename NameOf>
    std::pair<std::uint32_t, bool> insert(std::string_view name, std::uint32_t value, const NameOf& name_of) {
        if (2 * (size_ + 1) > slots_.size()) grow();
        const std::uint32_t hash = hash_of(name);
        Slot& slot = slots_[probe(name, hash, name_of)];
        if (slot.occupied()) return {slot.value, false};
        slot = Slot{hash, value};
        ++size_;
        return {value, true};
    }

private:
    static constexpr std::uint32_t empty = UINT32_MAX;

    struct Slot {
        std::uint32_t hash = 0;
        std::uint32_t value = empty;
        [[nodiscard]] bool occupied() const { return value != empty; }
    };

    static std::uint32_t hash_of(std::string_view name) {
        const std::size_t h = std::hash<std::string_view>{}(name);
        return static_cast<std::uint32_t>(h ^ (h >> 32));
    }
    [[nodiscard]] std::size_t mask() const { return slots_.size() - 1; }

    // The slot holding `name`, or the empty slot where it would go. The
    // table is never full (at most half), so the probe always ends.
    template <typename NameOf>
    [[nodiscard]] std::size_t probe(std::string_view name, std::uint32_t hash, const NameOf& name_of) const {
        std::size_t i = hash & mask();
        for (; slots_[i].occupied(); i = (i + 1) & mask()) {
            if (slots_[i].hash == hash && name_of(slots_[i].value) == name) break;
        }
        return i;
    }

    // The stored hashes make a rehash a pass over this array alone, without
    // touching any name.
    void grow() {
        std::vector<Slot> old = std::move(slots_);
        slots_.assign(old.empty() ? 16 : 2 * old.size(), Slot{});
        for (const Slot& s : old) {
            if (!s.occupied()) continue;
            std::size_t i = s.hash & mask();
            while (slots_[i].occupied()) i = (i + 1) & mask();
            slots_[i] = s;
        }
    }

    std::vector<Slot> slots_;
    std::size_t size_ = 0;
};

}  // namespace gravelsim
