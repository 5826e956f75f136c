//! `station lesson`'s commands.

use std::path::PathBuf;

use clap::Subcommand;

#[derive(Debug, Subcommand)]
pub enum LessonCmd {
    /// Every lesson with its minutes, state and best score.
    #[command(after_help = "Example: station lesson list")]
    List,
    /// Compile your copy of lesson N and run its tests; a driving lesson
    /// then drives its scenarios beside the paper rule and glide (a score
    /// table, speed and time-space plots as PNG and SVG); the ROS lesson
    /// runs your node against an RSU on an embedded master.
    #[command(after_help = "Example: station lesson run 10")]
    Run {
        n: u8,
        /// Where the plots go (default: out/lNN in the lessons folder).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run lesson N (default: the first not passed) at every save of its
    /// file; type h (hint), n (next lesson) or q (quit) and enter.
    #[command(after_help = "Example: station lesson watch 3")]
    Watch { n: Option<u8> },
    /// The next hint of lesson N: a nudge first, then the key idea.
    #[command(after_help = "Example: station lesson hint 1")]
    Hint { n: u8 },
    /// Put the shipped exercise back (your copy is kept as .rs.bak).
    #[command(after_help = "Example: station lesson reset 4")]
    Reset { n: u8 },
    /// The instructor's solution of lesson N, once it has passed.
    #[command(after_help = "Example: station lesson solution 1")]
    Solution { n: u8 },
    /// The maintainer's checker: every exercise compiles and fails its
    /// tests as shipped; every solution passes them, its run and clippy;
    /// and no mutant of a solution's exercise region passes what the
    /// station judges the lesson by.
    #[command(after_help = "Example: station lesson check")]
    Check {
        /// Leave out the mutation pass (minutes): only the verdicts.
        #[arg(long)]
        no_mutants: bool,
        /// Mutate only these lessons' solutions (default: all), e.g. 13,14.
        #[arg(long, value_delimiter = ',')]
        mutate: Vec<u8>,
    },
    /// The instructor's verdict: every lesson of each student's work
    /// folder (or .tar/.tar.gz archive of one) judged again, the shipped
    /// tests and hidden scenarios, never progress.json; every build and run
    /// in a sandbox (bwrap: no network, no write outside the scratch
    /// folder). One row per student and lesson (CSV, or JSON with --json);
    /// exits 1 if any row fails.
    #[command(after_help = "Example: station lesson grade submissions/*.tar.gz > grades.csv")]
    Grade {
        /// Students' work folders or archives of them.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        #[arg(long)]
        json: bool,
        /// Run without the sandbox (trusted work only: a submission's code
        /// then runs as you).
        #[arg(long)]
        no_sandbox: bool,
        /// The hidden scenarios' seed (default: drawn now, and printed).
        #[arg(long)]
        seed: Option<u64>,
        /// Where submissions are unpacked and built (default:
        /// target/lessons-grade of the checkout).
        #[arg(long)]
        scratch: Option<PathBuf>,
        /// The build folder (default: SCRATCH/target; the first grading
        /// builds the dependencies once).
        #[arg(long)]
        target_dir: Option<PathBuf>,
        /// Only these lessons (default: all), e.g. 1,2,3.
        #[arg(long, value_delimiter = ',')]
        lessons: Vec<u8>,
    },
    /// The class's capstone ranked: the graded rows (`grade --json`
    /// files) of lesson 16 by composite score, lower first; failed runs
    /// listed, never ranked.
    #[command(
        after_help = "Example: station lesson grade --json class/* > graded.json && station lesson leaderboard graded.json"
    )]
    Leaderboard {
        /// Files written by `station lesson grade --json`.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// The instructor's export of what the students' own progress.json
    /// says (self-reported: `grade` is the verdict): per lesson passed,
    /// attempts, best scores, time to the first pass (CSV, or JSON with
    /// --json).
    #[command(after_help = "Example: station lesson report --student alice --json > alice.json")]
    Report {
        #[arg(long)]
        json: bool,
        /// The name on every row (default: the login name).
        #[arg(long)]
        student: Option<String>,
    },
}
