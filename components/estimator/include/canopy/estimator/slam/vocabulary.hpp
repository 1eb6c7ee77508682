// A vocabulary of binary visual words for place recognition (Gálvez-López & Tardós 2012,
// the DBoW2 scheme OKVIS2 uses): a tree of k-medians clusters of ORB descriptors,
// `levels` deep with `branching` children per node, whose leaves are the words. A word's
// weight is its inverse document frequency over the training images, ln(N / n_word); an
// image becomes a bag-of-words vector of TF-IDF weights, L1-normalised, and two vectors
// score 1 − ½‖a − b‖₁ ∈ [0, 1] (1: the same words in the same proportions).
//
// Training is deterministic: k-means++ seeding from a seeded mt19937_64 (its raw output,
// which the standard fixes), ties broken by index, so two trainings on the same
// descriptors save byte-identical files.
#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "canopy/estimator/vio/stereo_frontend.hpp"
#include "canopy/fields.hpp"

namespace canopy::estimator::slam {

using vio::Descriptor;
using WordId = std::uint32_t;
// Word → TF-IDF weight, L1-normalised (the weights sum to 1 unless it is empty).
using BowVector = std::map<WordId, double>;

struct VocabularyOptions {
  // k^L words. OKVIS2's vocabulary has 9³ = 729; trained on 320 rendered forest views
  // (240,000 descriptors, canopy-vocab's default), 729 words found 16 of 20 places seen
  // again, 9⁴ = 6561 found 18 (all in the top 3), 9⁵ 17: a view of ~750 keypoints lit
  // half of 729 words, so every view looked alike.
  int branching = 9;
  int levels = 4;
  int max_iterations = 25;  // of k-medians per node, unless the assignment settles first
  std::uint64_t seed = 1;
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(
        field("branching", branching, "children per node of the vocabulary tree (k)", Bounds::range(2, 64)));
    visit(field("levels", levels, "depth of the vocabulary tree (L): up to k^L words", Bounds::range(1, 8)));
    visit(field("max_iterations", max_iterations, "k-medians iterations per node", Bounds::range(1, 1000)));
  }
};

class Vocabulary {
 public:
  // Clusters the descriptors of `images` (each entry one training image's descriptors;
  // the inverse document frequency counts the images a word occurs in). Throws
  // std::invalid_argument on invalid options or when there is no descriptor at all.
  static Vocabulary train(const std::vector<std::vector<Descriptor>>& images,
                          const VocabularyOptions& options);
  // Reads a file written by save(); throws std::runtime_error naming the file and what is
  // wrong with it (missing, not a vocabulary, another format version, truncated, or a
  // checksum that does not match its content).
  static Vocabulary load(const std::string& path);
  // Writes the versioned binary format: magic, version, shape, nodes, weights, CRC-32.
  // Throws std::runtime_error when the file cannot be written.
  void save(const std::string& path) const;

  std::size_t size() const { return word_node_.size(); }  // words
  int branching() const { return branching_; }
  int levels() const { return levels_; }
  // The leaf reached by descending to the nearest child (Hamming distance) at each level.
  WordId word(const Descriptor& descriptor) const;
  double weight(WordId word) const { return weight_.at(word); }
  BowVector transform(const std::vector<Descriptor>& descriptors) const;
  static double score(const BowVector& a, const BowVector& b);

 private:
  struct Node {
    Descriptor centre{};
    std::vector<std::uint32_t> children;  // empty for a word
    WordId word = 0;
  };
  Vocabulary() = default;
  void grow(std::uint32_t node, const std::vector<const Descriptor*>& members, int level,
            const VocabularyOptions& options, std::mt19937_64& rng);
  void make_word(std::uint32_t node);

  int branching_ = 0, levels_ = 0;
  std::vector<Node> nodes_;               // nodes_[0] is the root
  std::vector<std::uint32_t> word_node_;  // word → its node
  std::vector<double> weight_;            // word → IDF weight
};

}  // namespace canopy::estimator::slam
