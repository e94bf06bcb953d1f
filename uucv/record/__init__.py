"""The record of a run, in its stages: the pieces collected as the run goes (``collect``), the
result they make (``result``), its numbers (``metrics``), and what is written from it: the data
files (``files``), the paper's figures (``figures``) and the rerun recording (``rerun``)."""
