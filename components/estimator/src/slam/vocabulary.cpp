#include "canopy/estimator/slam/vocabulary.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace canopy::estimator::slam {

namespace {

constexpr char kMagic[8] = {'C', 'N', 'P', 'Y', 'V', 'O', 'C', 'B'};
constexpr std::uint32_t kFormatVersion = 1;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr std::size_t kNodeBytes = 32 + 3 * 4;

// A uniform double in [0, 1) from the generator's raw output (the standard fixes
// mt19937_64's sequence, not the distributions' algorithms).
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// The bitwise majority of the members (a tie gives 0): the k-medians centre in Hamming space.
Descriptor majority(const std::vector<const Descriptor*>& members) {
  std::array<int, 256> ones{};
  for (const Descriptor* d : members)
    for (int bit = 0; bit < 256; ++bit) ones[bit] += ((*d)[bit / 8] >> (bit % 8)) & 1;
  Descriptor centre{};
  for (int bit = 0; bit < 256; ++bit)
    if (2 * ones[bit] > static_cast<int>(members.size())) centre[bit / 8] |= std::uint8_t(1u << (bit % 8));
  return centre;
}

std::size_t nearest(const Descriptor& d, const std::vector<Descriptor>& centres) {
  std::size_t best = 0;
  int best_distance = std::numeric_limits<int>::max();
  for (std::size_t c = 0; c < centres.size(); ++c) {
    const int distance = vio::hamming_distance(d, centres[c]);
    if (distance < best_distance) best = c, best_distance = distance;  // ties: the lower index
  }
  return best;
}

// k-means++ seeding: the first centre uniformly, each next one with probability ∝ the
// squared distance to the nearest centre chosen so far.
std::vector<Descriptor> seed_centres(const std::vector<const Descriptor*>& members, std::size_t k,
                                     std::mt19937_64& rng) {
  std::vector<Descriptor> centres{*members[rng() % members.size()]};
  std::vector<double> squared(members.size());
  while (centres.size() < k) {
    double total = 0;
    for (std::size_t i = 0; i < members.size(); ++i) {
      const double d = vio::hamming_distance(*members[i], centres[nearest(*members[i], centres)]);
      total += squared[i] = d * d;
    }
    if (total == 0) break;  // every member equals a centre already
    double target = uniform(rng) * total;
    std::size_t pick = 0;
    while (pick + 1 < members.size() && (target -= squared[pick]) >= 0) ++pick;
    centres.push_back(*members[pick]);
  }
  return centres;
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_f64(std::string& out, double v) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
}

// CRC-32 (IEEE 802.3, zlib's crc32), bitwise: a vocabulary is read once.
std::uint32_t crc32(const char* data, std::size_t size) {
  std::uint32_t crc = 0xffffffffu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= static_cast<std::uint8_t>(data[i]);
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

// Reads the fields of a vocabulary file in order, with the file's name in every error.
class Reader {
 public:
  Reader(const std::string& bytes, std::string path) : bytes_(bytes), path_(std::move(path)) {}
  std::uint32_t u32(const char* what) {
    need(4, what);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(static_cast<std::uint8_t>(bytes_[at_++])) << (8 * i);
    return v;
  }
  double f64(const char* what) {
    need(8, what);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t(static_cast<std::uint8_t>(bytes_[at_++])) << (8 * i);
    return std::bit_cast<double>(v);
  }
  Descriptor descriptor(const char* what) {
    need(32, what);
    Descriptor d;
    std::memcpy(d.data(), bytes_.data() + at_, 32);
    at_ += 32;
    return d;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("vocabulary " + path_ + ": " + why);
  }

 private:
  void need(std::size_t n, const char* what) const {
    if (at_ + n > bytes_.size() - 4) fail(std::string("truncated: it ends in its ") + what);
  }
  const std::string& bytes_;
  std::string path_;
  std::size_t at_ = sizeof(kMagic);
};

}  // namespace

bool VocabularyOptions::IsValid(std::string* error) const {
  if (branching < 2 || branching > 64)
    return invalid(error, "VocabularyOptions: branching must be in [2, 64], got ", branching);
  if (levels < 1 || levels > 8)
    return invalid(error, "VocabularyOptions: levels must be in [1, 8], got ", levels);
  if (std::pow(double(branching), levels) > 1e7)
    return invalid(error, "VocabularyOptions: branching^levels must be at most 1e7 words, got ", branching,
                   "^", levels);
  if (max_iterations < 1)
    return invalid(error, "VocabularyOptions: max_iterations must be >= 1, got ", max_iterations);
  return true;
}

Vocabulary Vocabulary::train(const std::vector<std::vector<Descriptor>>& images,
                             const VocabularyOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  std::vector<const Descriptor*> all;
  for (const auto& image : images)
    for (const Descriptor& d : image) all.push_back(&d);
  if (all.empty()) throw std::invalid_argument("Vocabulary::train: no descriptors to train on");
  Vocabulary v;
  v.branching_ = options.branching;
  v.levels_ = options.levels;
  v.nodes_.emplace_back();
  v.nodes_[0].centre = majority(all);
  std::mt19937_64 rng(options.seed);
  v.grow(0, all, 0, options, rng);
  // Inverse document frequency: ln(N / images the word occurs in); 0 for a word in none.
  std::vector<int> documents(v.size(), 0);
  for (const auto& image : images) {
    std::set<WordId> words;
    for (const Descriptor& d : image) words.insert(v.word(d));
    for (WordId w : words) ++documents[w];
  }
  v.weight_.resize(v.size());
  for (std::size_t w = 0; w < v.size(); ++w)
    v.weight_[w] = documents[w] > 0 ? std::log(double(images.size()) / documents[w]) : 0.0;
  return v;
}

// Clusters `members` into up to k children of `node` (k-medians from k-means++ seeds; a
// node with at most k members gets one child per member) and recurses into each; a
// node at the last level, or with one member, is a word.
void Vocabulary::grow(std::uint32_t node, const std::vector<const Descriptor*>& members, int level,
                      const VocabularyOptions& options, std::mt19937_64& rng) {
  if (level == levels_ || members.size() <= 1) return make_word(node);
  std::vector<Descriptor> centres;
  std::vector<std::size_t> cluster(members.size(), 0);
  if (members.size() <= static_cast<std::size_t>(branching_)) {
    for (std::size_t i = 0; i < members.size(); ++i) centres.push_back(*members[i]), cluster[i] = i;
  } else {
    centres = seed_centres(members, static_cast<std::size_t>(branching_), rng);
    for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
      bool changed = iteration == 0;
      for (std::size_t i = 0; i < members.size(); ++i) {
        const std::size_t c = nearest(*members[i], centres);
        changed |= c != cluster[i];
        cluster[i] = c;
      }
      if (!changed) break;
      std::vector<std::vector<const Descriptor*>> in(centres.size());
      for (std::size_t i = 0; i < members.size(); ++i) in[cluster[i]].push_back(members[i]);
      for (std::size_t c = 0; c < centres.size(); ++c)
        if (!in[c].empty()) centres[c] = majority(in[c]);  // an emptied cluster keeps its centre
    }
  }
  std::vector<std::vector<const Descriptor*>> groups(centres.size());
  for (std::size_t i = 0; i < members.size(); ++i) groups[cluster[i]].push_back(members[i]);
  // The children are consecutive nodes (the file stores the first and the count).
  std::vector<std::size_t> kept;
  for (std::size_t c = 0; c < centres.size(); ++c) {
    if (groups[c].empty()) continue;
    kept.push_back(c);
    nodes_[node].children.push_back(static_cast<std::uint32_t>(nodes_.size()));
    nodes_.emplace_back();
    nodes_.back().centre = centres[c];
  }
  const std::vector<std::uint32_t> children = nodes_[node].children;
  for (std::size_t i = 0; i < kept.size(); ++i) grow(children[i], groups[kept[i]], level + 1, options, rng);
}

void Vocabulary::make_word(std::uint32_t node) {
  nodes_[node].word = static_cast<WordId>(word_node_.size());
  word_node_.push_back(node);
}

WordId Vocabulary::word(const Descriptor& descriptor) const {
  const Node* node = &nodes_[0];
  while (!node->children.empty()) {
    std::uint32_t best = node->children[0];
    int best_distance = std::numeric_limits<int>::max();
    for (std::uint32_t child : node->children) {
      const int distance = vio::hamming_distance(descriptor, nodes_[child].centre);
      if (distance < best_distance) best = child, best_distance = distance;
    }
    node = &nodes_[best];
  }
  return node->word;
}

BowVector Vocabulary::transform(const std::vector<Descriptor>& descriptors) const {
  BowVector v;
  double total = 0;
  for (const Descriptor& d : descriptors) {
    const WordId w = word(d);
    if (weight_[w] <= 0) continue;  // in every training image (or in none): says nothing of a place
    v[w] += weight_[w];
    total += weight_[w];
  }
  for (auto& entry : v) entry.second /= total;
  return v;
}

double Vocabulary::score(const BowVector& a, const BowVector& b) {
  // For L1-normalised vectors, 1 − ½‖a − b‖₁ = ½ Σ over common words (|a| + |b| − |a − b|).
  double sum = 0;
  auto i = a.begin();
  auto j = b.begin();
  while (i != a.end() && j != b.end()) {
    if (i->first < j->first) {
      ++i;
    } else if (j->first < i->first) {
      ++j;
    } else {
      sum += std::abs(i->second) + std::abs(j->second) - std::abs(i->second - j->second);
      ++i, ++j;
    }
  }
  return 0.5 * sum;
}

void Vocabulary::save(const std::string& path) const {
  std::string out(kMagic, sizeof(kMagic));
  put_u32(out, kFormatVersion);
  put_u32(out, static_cast<std::uint32_t>(branching_));
  put_u32(out, static_cast<std::uint32_t>(levels_));
  put_u32(out, static_cast<std::uint32_t>(nodes_.size()));
  put_u32(out, static_cast<std::uint32_t>(word_node_.size()));
  for (const Node& n : nodes_) {
    out.append(reinterpret_cast<const char*>(n.centre.data()), n.centre.size());
    put_u32(out, n.children.empty() ? kNone : n.children.front());
    put_u32(out, static_cast<std::uint32_t>(n.children.size()));
    put_u32(out, n.children.empty() ? n.word : kNone);
  }
  for (double w : weight_) put_f64(out, w);
  put_u32(out, crc32(out.data(), out.size()));
  std::ofstream file(path, std::ios::binary);
  file.write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!file) throw std::runtime_error("vocabulary " + path + ": cannot write it");
}

Vocabulary Vocabulary::load(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("vocabulary " + path + ": cannot open it");
  std::ostringstream content;
  content << file.rdbuf();
  const std::string bytes = content.str();
  Reader in(bytes, path);
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    in.fail("not a Canopy vocabulary (it does not start with CNPYVOCB)");
  if (bytes.size() < sizeof(kMagic) + 8) in.fail("truncated: it ends before its checksum");
  if (const std::uint32_t version = in.u32("format version"); version != kFormatVersion)
    in.fail("format version " + std::to_string(version) + ", this build reads version " +
            std::to_string(kFormatVersion));
  std::uint32_t stored = 0;
  for (int i = 0; i < 4; ++i)
    stored |= std::uint32_t(static_cast<std::uint8_t>(bytes[bytes.size() - 4 + i])) << (8 * i);
  if (stored != crc32(bytes.data(), bytes.size() - 4))
    in.fail("its CRC-32 does not match its content (a damaged or truncated file)");
  Vocabulary v;
  v.branching_ = static_cast<int>(in.u32("branching"));
  v.levels_ = static_cast<int>(in.u32("levels"));
  const std::uint32_t node_count = in.u32("node count"), word_count = in.u32("word count");
  if (node_count == 0 || word_count == 0 || word_count > node_count || node_count > bytes.size() / kNodeBytes)
    in.fail("implausible sizes: " + std::to_string(node_count) + " nodes, " + std::to_string(word_count) +
            " words");
  v.nodes_.resize(node_count);
  v.word_node_.assign(word_count, kNone);
  for (std::uint32_t i = 0; i < node_count; ++i) {
    Node& n = v.nodes_[i];
    n.centre = in.descriptor("nodes");
    const std::uint32_t first = in.u32("nodes"), count = in.u32("nodes"), word = in.u32("nodes");
    if (count == 0) {
      if (word >= word_count || v.word_node_[word] != kNone)
        in.fail("node " + std::to_string(i) + " has a bad word id");
      n.word = word;
      v.word_node_[word] = i;
    } else {
      if (first <= i || first + std::uint64_t(count) > node_count)
        in.fail("node " + std::to_string(i) + " has children out of range");
      for (std::uint32_t c = 0; c < count; ++c) n.children.push_back(first + c);
    }
  }
  if (std::find(v.word_node_.begin(), v.word_node_.end(), kNone) != v.word_node_.end())
    in.fail("a word without its node");
  v.weight_.resize(word_count);
  for (double& w : v.weight_) w = in.f64("word weights");
  return v;
}

}  // namespace canopy::estimator::slam
