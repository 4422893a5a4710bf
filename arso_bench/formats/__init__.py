"""A store's runs in the data formats of the field's post-processors: COCO's (:mod:`.coco`,
read by cocopp) and IOHprofiler's (:mod:`.ioh`, read by IOHanalyzer and iohinspector), both
from the best-so-far curves of :mod:`.best_so_far`, on the report's target base."""
